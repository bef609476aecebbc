/**
 * Browser entry of the `magcal` package (package.json `exports`, `default`).
 * Works from any static server without a bundler, and in bundlers (Vite,
 * esbuild, webpack): it pulls in no worker; workers are in `magcal/worker`.
 * @module magcal
 */
import { loadModule, loadSimModule } from './loader.web.js';
import { instanceFactory } from './instance.js';

/**
 * Loads the wasm module once per wasm source and resolves to the API object.
 * @type {(options?: import('../index.d.ts').CreateMagcalOptions) => Promise<import('../index.d.ts').Magcal>}
 */
export const createMagcal = instanceFactory(loadModule, loadSimModule);
export * from './common.js';
