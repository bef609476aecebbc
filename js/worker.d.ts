// Type declarations of `magcal/worker` (src/worker.node.js in Node,
// src/worker.web.js in browsers): calibration off the main thread.
import type { AzimuthSet, InterleavedSets, CalibrateOptions, CalibrationResult } from './index.js';

/** A worker (worker_threads in Node, a module Web Worker in browsers) with its own wasm instance. */
export interface CalibrationWorker {
  calibrate(sets: AzimuthSet[] | InterleavedSets, options?: CalibrateOptions): Promise<CalibrationResult>;
  terminate(): void;
}

/**
 * Where the worker's wasm (and, in browsers, its script) comes from.
 * locateFile cannot cross to a worker; give wasmUrl or wasmBinary.
 */
export interface CalibrationWorkerOptions {
  /** URL of magcal_wasm.wasm as the worker should load it (Node: also a path or file: URL). */
  wasmUrl?: string | URL;
  /** The module's bytes (copied to the worker). */
  wasmBinary?: ArrayBuffer | Uint8Array;
  /** Browsers: the worker script's URL when a bundler moved it (default: src/worker/web-worker.js next to the entry). */
  workerUrl?: string | URL;
}

/** Starts a calibration worker; reuse it for many calls, terminate() when done. */
export declare function createCalibrationWorker(options?: CalibrationWorkerOptions): CalibrationWorker;
/** One calibration off the main thread; rejects with MagcalError like calibrate() throws. */
export declare function calibrateInWorker(
  sets: AzimuthSet[] | InterleavedSets,
  options?: CalibrateOptions,
  workerOptions?: CalibrationWorkerOptions,
): Promise<CalibrationResult>;
