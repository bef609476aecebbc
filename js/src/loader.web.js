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
import { instantiate } from './instantiate.js';
import { absolute, diagnose, loadFailed } from './load-error.js';

/**
 * Where an unbundled file of the package would be. Neither the path nor
 * import.meta.url is written inside the new URL(): a bundler would take a
 * literal path for an asset to emit, and a variable one with import.meta.url
 * for a module context to build.
 * @param {string} rel
 */
const here = import.meta.url;
const beside = (rel) => new URL(rel, here).href;
/** The URL a browser's failed dynamic import names in its message, if any. @param {unknown} e */
const urlIn = (e) => /(?:https?|file|blob):\/\/[^\s'"()]+/.exec(String(/** @type {any} */ (e)?.message ?? e))?.[0];

const GLUE = '../dist/magcal_wasm.mjs';
const SIM = '../dist/magcal_sim.mjs';
/**
 * @param {import('./loader.options.js').LoaderOptions} [o]
 * @returns {Promise<any>} the Embind module
 */
export async function loadModule(o = {}) {
  let factory;
  try {
    ({ default: factory } = await import('../dist/magcal_wasm.mjs'));
  } catch (e) {
    const url = urlIn(e) ?? beside(GLUE);
    throw loadFailed('the wasm glue (dist/magcal_wasm.mjs)', url, String(/** @type {any} */ (e)?.message ?? e), null,
      'src/loader.web.js imports it: the package is incomplete (run scripts/build-wasm.sh) or a bundler did not include it');
  }
  return instantiate(factory, o);
}

/**
 * The simulator's module, loaded by magcal.loadSimulator() (or at start
 * with {simulator: 'atStart'}). Its wasm is inlined in the glue, so this one
 * dynamic import is all a bundler has to follow (no second wasm URL to
 * pass); `simulatorUrl` replaces it where a bundler cannot build it.
 * @param {import('./loader.options.js').LoaderOptions} [o]
 * @returns {Promise<any>} the Embind module
 */
export async function loadSimModule(o = {}) {
  let factory;
  try {
    ({ default: factory } = o.simulatorUrl !== undefined
      ? await import(/* webpackIgnore: true */ /* @vite-ignore */ o.simulatorUrl)
      : await import('../dist/magcal_sim.mjs'));
  } catch (e) {
    const url = o.simulatorUrl !== undefined ? absolute(o.simulatorUrl) : urlIn(e) ?? beside(SIM);
    const reason = await diagnose(url, 'script', e);
    throw loadFailed("the simulator's module (dist/magcal_sim.mjs)", url, reason, "createMagcal({ simulatorUrl })",
      'it is needed only by simulate(), verify() and describe()');
  }
  return factory();
}
