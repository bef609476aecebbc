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
import { loadFailed } from './load-error.js';

const dist = new URL('../dist/', import.meta.url);

/** @param {string} where a path or a URL @returns {Promise<Uint8Array>} */
async function bytesFrom(where) {
  if (/^https?:/i.test(where)) {
    let r;
    try {
      r = await fetch(where);
    } catch (e) {
      throw new Error(`the request failed (${/** @type {any} */ (e)?.cause?.code ?? /** @type {any} */ (e)?.message})`);
    }
    if (!r.ok) throw new Error(`HTTP ${r.status}${r.statusText ? ` ${r.statusText}` : ''}`);
    return new Uint8Array(await r.arrayBuffer());
  }
  const path = /^file:/i.test(where) ? fileURLToPath(where) : where;
  try {
    return await readFile(path);
  } catch (e) {
    const err = /** @type {any} */ (e);
    throw new Error(err.code === 'ENOENT' ? `no such file (${path})` : `${err.code ?? ''} ${err.message}`.trim());
  }
}

/** @param {Uint8Array} b */
const isWasm = (b) => b.length >= 4 && b[0] === 0 && b[1] === 0x61 && b[2] === 0x73 && b[3] === 0x6d;

/**
 * @param {import('./loader.options.js').LoaderOptions} [o]
 * @returns {Promise<any>} the Embind module
 */
export async function loadModule(o = {}) {
  let factory;
  const glue = new URL('magcal_wasm.mjs', dist);
  try {
    ({ default: factory } = await import(glue.href));
  } catch (e) {
    throw loadFailed('the wasm glue', fileURLToPath(glue), /** @type {Error} */ (e).message, null, 'the package is incomplete: run scripts/build-wasm.sh');
  }
  let wasmBinary;
  const option = o.locateFile ? 'createMagcal({ locateFile })' : 'createMagcal({ wasmUrl })';
  let where = 'the wasmBinary bytes';
  if (o.wasmBinary) wasmBinary = o.wasmBinary instanceof Uint8Array ? o.wasmBinary : new Uint8Array(o.wasmBinary);
  else {
    where = String(o.wasmUrl ?? (o.locateFile ? o.locateFile('magcal_wasm.wasm', fileURLToPath(dist)) : pathToFileURL(fileURLToPath(new URL('magcal_wasm.wasm', dist))).href));
    try {
      wasmBinary = await bytesFrom(where);
    } catch (e) {
      throw loadFailed('the wasm module', where, /** @type {Error} */ (e).message, option);
    }
    if (!isWasm(wasmBinary))
      throw loadFailed('the wasm module', where, `${wasmBinary.length} bytes that are not wasm (they start ${JSON.stringify(new TextDecoder().decode(wasmBinary.subarray(0, 4)))})`, option);
  }
  try {
    return await factory({ wasmBinary });
  } catch (e) {
    // The bytes are wasm but not this glue's: another build or version.
    throw loadFailed('the wasm module', where, /** @type {Error} */ (e).message, null,
      `the .wasm must be the magcal_wasm.wasm built with this package's glue (${fileURLToPath(glue)}); ${o.wasmBinary ? 'createMagcal({ wasmBinary })' : option} gave another`);
  }
}

/**
 * The simulator's module (built with its wasm inlined: one file, no bytes to
 * hand over), loaded by magcal.loadSimulator(): from dist/, or from
 * `simulatorUrl` (a path or a file: URL).
 * @param {import('./loader.options.js').LoaderOptions} [o]
 * @returns {Promise<any>} the Embind module
 */
export async function loadSimModule(o = {}) {
  const url = o.simulatorUrl === undefined ? new URL('magcal_sim.mjs', dist).href
    : /^[a-z][a-z0-9+.-]*:/i.test(o.simulatorUrl) && !/^[a-z]:[\\/]/i.test(o.simulatorUrl) ? o.simulatorUrl : pathToFileURL(o.simulatorUrl).href;
  let factory;
  try {
    ({ default: factory } = await import(url));
  } catch (e) {
    const err = /** @type {any} */ (e);
    const reason = err.code === 'ERR_MODULE_NOT_FOUND' ? 'no such file' : `${err.code ?? ''} ${err.message}`.trim();
    throw loadFailed("the simulator's module (dist/magcal_sim.mjs)", /^file:/.test(url) ? fileURLToPath(url) : url, reason, 'createMagcal({ simulatorUrl })',
      'it is needed only by simulate(), verify() and describe()');
  }
  return factory();
}
