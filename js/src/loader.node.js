/**
 * Loads the wasm module in Node. 3.1.6's ES6 glue cannot fetch or read the
 * .wasm itself in Node's ESM scope (docs/toolchain.md), so the bytes are read
 * here and handed over as `wasmBinary`: from dist/ by default, from
 * `wasmUrl` (a path, a file: URL, or http(s) through fetch), from the path
 * `locateFile('magcal_wasm.wasm', distDir)` returns, or `wasmBinary` as given.
 * @module magcal/loader.node
 */
import { readFile } from 'node:fs/promises';
import { fileURLToPath, pathToFileURL } from 'node:url';

const dist = new URL('../dist/', import.meta.url);

/** @param {string} where a path or a URL @returns {Promise<Uint8Array>} */
async function bytesFrom(where) {
  if (/^https?:/i.test(where)) {
    const r = await fetch(where);
    if (!r.ok) throw new Error(`magcal: fetching ${where} gave HTTP ${r.status}`);
    return new Uint8Array(await r.arrayBuffer());
  }
  const path = /^file:/i.test(where) ? fileURLToPath(where) : where;
  return readFile(path);
}

/**
 * @param {import('./loader.options.js').LoaderOptions} [o]
 * @returns {Promise<any>} the Embind module
 */
export async function loadModule(o = {}) {
  let factory;
  try {
    ({ default: factory } = await import(new URL('magcal_wasm.mjs', dist).href));
  } catch (e) {
    throw new Error(`magcal: the wasm build is missing from ${fileURLToPath(dist)} (run scripts/build-wasm.sh): ${/** @type {Error} */ (e).message}`);
  }
  let wasmBinary;
  if (o.wasmBinary) wasmBinary = o.wasmBinary instanceof Uint8Array ? o.wasmBinary : new Uint8Array(o.wasmBinary);
  else {
    const where = o.wasmUrl ?? (o.locateFile ? o.locateFile('magcal_wasm.wasm', fileURLToPath(dist)) : pathToFileURL(fileURLToPath(new URL('magcal_wasm.wasm', dist))).href);
    try {
      wasmBinary = await bytesFrom(String(where));
    } catch (e) {
      throw new Error(`magcal: cannot read the wasm from ${where}: ${/** @type {Error} */ (e).message}`);
    }
  }
  return factory({ wasmBinary });
}

/**
 * The simulator's module (built with its wasm inlined: one file, no bytes to
 * hand over), loaded on demand by magcal.loadSimulator().
 * @returns {Promise<any>} the Embind module
 */
export async function loadSimModule() {
  const { default: factory } = await import(new URL('magcal_sim.mjs', dist).href);
  return factory();
}
