/**
 * Loads the wasm module in a browser (or a Web Worker): the glue finds
 * magcal_wasm.wasm next to itself through import.meta.url and compiles it
 * while it downloads. The server must send it as application/wasm.
 * @module magcal/loader.web
 */

/** @returns {Promise<any>} the Embind module */
export async function loadModule() {
  const { default: factory } = await import('../dist/magcal_wasm.mjs');
  return factory();
}
