/**
 * Loads the wasm module in a browser (or a Web Worker). By default the glue
 * finds magcal_wasm.wasm next to itself through
 * `new URL('magcal_wasm.wasm', import.meta.url)` and compiles it while it
 * downloads (the server must send it as application/wasm). A bundler that
 * does not follow that pattern (esbuild), or a dev server that moves the
 * glue (Vite's dependency pre-bundling), needs `wasmUrl`, `locateFile` or
 * `wasmBinary` (see the README's "Bundlers" section).
 * @module magcal/loader.web
 */
import { glueOptions } from './loader.options.js';

/**
 * @param {import('./loader.options.js').LoaderOptions} [o]
 * @returns {Promise<any>} the Embind module
 */
export async function loadModule(o = {}) {
  const { default: factory } = await import('../dist/magcal_wasm.mjs');
  return factory(glueOptions(o));
}

/**
 * The simulator's module, loaded on demand by magcal.loadSimulator(). Its
 * wasm is inlined in the glue, so this one dynamic import is all a bundler
 * has to follow (no second wasm URL to pass).
 * @returns {Promise<any>} the Embind module
 */
export async function loadSimModule() {
  const { default: factory } = await import('../dist/magcal_sim.mjs');
  return factory();
}
