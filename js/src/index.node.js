/**
 * Node entry of the `magcal` package (package.json `exports`, condition `node`).
 * Workers are in `magcal/worker`.
 * @module magcal
 */
import { loadModule, loadSimModule } from './loader.node.js';
import { instanceFactory } from './instance.js';

/**
 * Loads the wasm module once per wasm source and resolves to the API object.
 * @type {(options?: import('../index.d.ts').CreateMagcalOptions) => Promise<import('../index.d.ts').Magcal>}
 */
export const createMagcal = instanceFactory(loadModule, loadSimModule);
export * from './common.js';
