/**
 * Node entry of the `magcal` package (package.json `exports`, condition `node`).
 * @module magcal
 */
import { loadModule } from './loader.node.js';
import { instanceFactory } from './instance.js';

/**
 * Loads the wasm module once and resolves to the API object.
 * @type {() => Promise<import('../index.d.ts').Magcal>}
 */
export const createMagcal = instanceFactory(loadModule);
export { calibrateInWorker, createCalibrationWorker } from './worker.node.js';
export * from './common.js';
