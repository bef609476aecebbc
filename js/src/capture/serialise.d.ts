// The types of serialise.js for the page's type check (js/app/tsconfig.json):
// session-worker.js imports sessionToJSON by this path, and TypeScript
// resolves it to this file first, so the check reads these declarations
// rather than the package's JavaScript (as index.d.ts beside index.js).
import type { CaptureSession, CaptureSessionOptions, SessionDocument, SourceFormat, TurnSelection } from '../../capture.js';
import type { Calibration, Magcal } from '../../index.js';

export declare const SESSION_SCHEMA: 'magcal.session';
export declare const SESSION_VERSION: 1;

/** What sessionToJSON reads: a CaptureSession, or its parts as the page's session worker rebuilds them. */
export interface SerialisableSession {
  createdAt: string;
  options: CaptureSessionOptions;
  azimuthsDeg: readonly number[];
  currentAzimuthDeg: number;
  sourceFormat: SourceFormat | null;
  totalSamples: number;
  sets: Map<number, { count: number; selection: TurnSelection; x: { view(): Float64Array }; y: { view(): Float64Array }; t: { view(): Float64Array } }>;
  calibration: Calibration | null;
  calibrationCurrent: boolean;
}

/** The "magcal.session" document of a session (savedAt: now). */
export declare function sessionToJSON(session: SerialisableSession): SessionDocument;
/** Reads a document into a new `Session` (the CaptureSession class); SCHEMA_ERROR naming the field. */
export declare function sessionFromJSON(Session: typeof CaptureSession, magcal: Magcal, json: string | object): CaptureSession;
