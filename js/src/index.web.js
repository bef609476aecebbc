/**
 * Browser entry of the `magcal` package (package.json `exports`, `default`).
 * Works from any static server without a bundler.
 * @module magcal
 */
import { loadModule } from './loader.web.js';
import { instanceFactory } from './instance.js';

/**
 * Loads the wasm module once and resolves to the API object.
 * @type {() => Promise<import('../index.d.ts').Magcal>}
 */
export const createMagcal = instanceFactory(loadModule);
export { calibrateInWorker, createCalibrationWorker } from './worker.web.js';
export * from './common.js';
