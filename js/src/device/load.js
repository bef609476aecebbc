/**
 * The device protocol's wasm module (dist/magcal_device.mjs, its wasm
 * inlined: one file), loaded once. A literal import specifier, so that a
 * bundler finds and ships the file as it does the simulator's.
 * @module magcal/device/load
 */
import { MagcalError } from '../errors.js';

/** @type {Promise<any> | null} */
let loading = null;

/** @returns {Promise<any>} the Embind module */
export function loadDeviceModule() {
  if (!loading)
    loading = import('../../dist/magcal_device.mjs').then(
      ({ default: factory }) => factory(),
      (e) => {
        loading = null;
        throw new MagcalError('LOAD_FAILED', `magcal: cannot load the device protocol's module (dist/magcal_device.mjs): ${e && e.message}; run scripts/build-wasm.sh`);
      },
    );
  return loading;
}
