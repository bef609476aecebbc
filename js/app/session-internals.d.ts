// The members of a CaptureSession (src/capture/session.js) that the page
// uses though js/capture.d.ts leaves them out of the published API: the
// per-azimuth sets, and the calibration with its revision, which the page
// sets itself (a calibration from the worker, a fitted correction). For the
// page's type check only (js/app/tsconfig.json).
import type { CaptureSession, TurnSelection } from '../capture.d.ts';
import type { Calibration, CalibrationResult, EllipseFit } from '../index.d.ts';

/** A growing column of samples (src/capture/azimuth-set.js Column). */
export interface SampleColumn {
  readonly length: number;
  /** The samples so far (a view of the column's buffer, valid until the next push). */
  view(): Float64Array;
}

/** One azimuth's samples, live fit and turn selection (src/capture/azimuth-set.js AzimuthSet). */
export interface SessionSet {
  readonly azimuthDeg: number;
  readonly count: number;
  readonly x: SampleColumn;
  readonly y: SampleColumn;
  readonly t: SampleColumn;
  /** 'all' or the 0-based index of the complete turn calibrate() uses. */
  selection: TurnSelection;
  fit: EllipseFit | null;
  fitError: string | null;
  /** Samples the cached coverage is for (-1: recompute). */
  coverageAt: number;
  /** Bumped by a Redo or a discard: the binary store rewrites the azimuth (saving.js). */
  readonly epoch: number;
  /** Takes a coverage and turn starts computed elsewhere (the session worker) for the samples so far. */
  useCoverage(coverage: unknown, turnStarts: unknown): void;
  refit(): void;
  /** The selected turn's samples (copies), or null when it is not complete. */
  selected(): { x: Float64Array; y: Float64Array } | null;
}

// Within the page's check every CaptureSession has them, so a session made
// here (new CaptureSession, fromJSON) is an AppSession without a cast.
declare module '../capture.js' {
  interface CaptureSession {
    readonly sets: Map<number, SessionSet>;
    /** The revision the calibration was computed at (calibrationCurrent compares it with revision). */
    calibrationRevision: number;
  }
}

/** The binary stored form's document (js/app/idb.js): a session document whose azimuths carry counts, not samples. */
export interface BinarySessionDocument extends Omit<import('../capture.d.ts').SessionDocument, 'schema' | 'version' | 'azimuths'> {
  schema: 'magcal.session.binary';
  version: 2;
  chunk: number;
  /** Bytes of samples (24 a sample). */
  bytes: number;
  azimuths: { azimuthDeg: number; count: number; selection: TurnSelection }[];
}

/** A session document whose columns are Float64Arrays (the binary form read back; CaptureSession.fromJSONAsync takes it). */
export interface ColumnSessionDocument extends Omit<import('../capture.d.ts').SessionDocument, 'azimuths'> {
  azimuths: { azimuthDeg: number; count: number; selection: TurnSelection; x: Float64Array; y: Float64Array; t: Float64Array }[];
}

/** The page's view of a CaptureSession: its calibration is written by the page too (calibrate.js, live-correction.js). */
export interface AppSession extends CaptureSession {
  calibration: CalibrationResult | Calibration | null;
  set(azimuthDeg: number): SessionSet;
  updateCoverage(set: SessionSet, force: boolean): void;
}

declare global {
  interface Window {
    /** The page's handle for its tests (app.js sets it; sessions.js keeps `session` the one shown). */
    magcalApp: { session: AppSession | null } & Record<string, unknown>;
  }
}
