/**
 * Runs the browser glue's factory (page and Web Worker alike) and turns its
 * failures into LOAD_FAILED errors. Kept apart from loader.web.js, whose
 * dynamic import of the simulator would split the worker's bundle.
 * @module magcal/instantiate
 */
import { glueOptions } from './loader.options.js';
import { absolute, diagnose, loadFailed } from './load-error.js';

const WASM_OPTION = 'createMagcal({ wasmUrl })';
const HTML_HINT = "a dev server that pre-bundles the package (Vite) moves the glue away from its wasm: pass wasmUrl (Vite: import wasmUrl from 'magcal/wasm?url') or exclude magcal from pre-bundling (optimizeDeps: { exclude: ['magcal'] })";

/**
 * Runs the glue's factory with createMagcal()'s options; when it fails,
 * throws LOAD_FAILED naming the URL the glue fetched and what is there.
 * @param {(m: any) => Promise<any>} factory the glue's default export
 * @param {import('./loader.options.js').LoaderOptions} o
 * @returns {Promise<any>} the Embind module
 */
export async function instantiate(factory, o) {
  const m = glueOptions(o);
  // The glue reports a failed fetch or compile through printErr, then
  // aborts with a message naming neither the URL nor the status; its lines
  // are kept for the error instead of being logged.
  /** @type {string[]} */
  const said = [];
  let loading = true;
  m.printErr = (/** @type {unknown} */ t) => (loading ? said.push(String(t)) : console.warn(t));
  try {
    return await factory(m);
  } catch (e) {
    // The URL the glue used (scripts/patch-glue.mjs makes the glue record it).
    const url = absolute(m.wasmFile ? String(m.wasmFile) : o.wasmUrl ?? '(unknown URL)');
    const original = /** @type {any} */ (e)?.message ?? String(e);
    if (o.wasmBinary) throw loadFailed('the wasm module', 'the wasmBinary bytes', original, null, "createMagcal({ wasmBinary }) must be given this package's magcal_wasm.wasm");
    const reason = await diagnose(url, 'wasm', `${original}${said.length ? ` (${said.join('; ')})` : ''}`);
    const option = o.locateFile ? 'createMagcal({ locateFile })' : WASM_OPTION;
    throw loadFailed('the wasm module', url, reason, option, /HTML page/.test(reason) || /\/\.vite\/deps\//.test(url) ? HTML_HINT : undefined);
  } finally {
    loading = false;
  }
}

