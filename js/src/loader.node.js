/**
 * Loads the wasm module in Node. 3.1.6's ES6 glue cannot fetch or read the
 * .wasm itself in Node's ESM scope (TOOLCHAIN.md), so the bytes are read
 * here and handed over as `wasmBinary`.
 * @module magcal/loader.node
 */
import { readFileSync } from 'node:fs';

const dist = new URL('../dist/', import.meta.url);

/** @returns {Promise<any>} the Embind module */
export async function loadModule() {
  let factory;
  try {
    ({ default: factory } = await import(new URL('magcal_wasm.mjs', dist).href));
  } catch (e) {
    throw new Error(`magcal: the wasm build is missing from ${dist.pathname} (run scripts/build-wasm.sh): ${/** @type {Error} */ (e).message}`);
  }
  return factory({ wasmBinary: readFileSync(new URL('magcal_wasm.wasm', dist)) });
}
