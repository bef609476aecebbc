// The types of protocol.js for the page's type check (js/app/tsconfig.json):
// calibrate.js imports client() by this path, and TypeScript resolves it to
// this file first, so the check reads these declarations rather than the
// package's JavaScript (as index.d.ts beside index.js).
import type { AzimuthSet, CalibrateOptions, CalibrationResult, InterleavedSets } from '../../index.js';

/** A request to a calibration worker (`S`: the sets, as calibrate() takes them). */
export interface CalibrationRequest<S = AzimuthSet[] | InterleavedSets> {
  id: number;
  sets: S;
  options?: CalibrateOptions;
}
/** Its reply: the calibration, or the error as plain data (rebuilt as a MagcalError by the client). */
export type CalibrationReply =
  | { id: number; calibration: CalibrationResult }
  | { id: number; error: { code: string; message: string; details?: object } };

/** Runs one request inside the worker. */
export declare function handle(apiPromise: Promise<{ calibrate(sets: AzimuthSet[] | InterleavedSets, options?: CalibrateOptions): CalibrationResult }>, msg: CalibrationRequest): Promise<CalibrationReply>;

/** Caller side: pairs replies with requests over any postMessage-style port; the sets are posted as given. */
export declare function client<S extends AzimuthSet[] | InterleavedSets = AzimuthSet[] | InterleavedSets>(post: (msg: CalibrationRequest<S>) => void, terminate: () => void): {
  onReply(reply: CalibrationReply): void;
  /** `e`: an error, or a promise of one; `dead`: the worker is gone. */
  onFailure(e: unknown, dead?: boolean): Promise<void>;
  api: {
    calibrate(sets: S, options?: CalibrateOptions): Promise<CalibrationResult>;
    terminate(): void;
  };
};

/** One calibration in a fresh worker made by `create`, terminated afterwards whatever the outcome. */
export declare function calibrateOnce(
  create: () => { calibrate(sets: AzimuthSet[] | InterleavedSets, options?: CalibrateOptions): Promise<CalibrationResult>; terminate(): void },
  sets: AzimuthSet[] | InterleavedSets, options?: CalibrateOptions,
): Promise<CalibrationResult>;
