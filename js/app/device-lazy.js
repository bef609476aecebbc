// The device protocol's module (magcal/device: the core's encoder and the
// C header, 70,650 B gzip with its wasm) is not loaded at page start: the
// first calibration on the page (its id and C header preview), an export or
// Send to device imports it, once. `device` is the module once loaded (null
// before), for the code that runs synchronously after a load was awaited.
/** @type {typeof import('../src/device/index.js') | null} */
export let device = null;
/** @type {Promise<typeof import('../src/device/index.js')> | null} */
let pending = null;

/** The device module, imported on the first call. */
export function loadDevice() {
  pending ??= import('../src/device/index.js').then((m) => (device = m));
  return pending;
}
