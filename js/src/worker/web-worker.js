// Module Web Worker entry: loads its own wasm instance and calibrates on
// request. The glue is imported statically (no code splitting), so bundlers
// can emit this worker as one file, also in the iife format (Vite's default).
import factory from '../../dist/magcal_wasm.mjs';
import { instanceFactory } from '../instance.js';
import { instantiate } from '../instantiate.js';
import { handle } from './protocol.js';

const createMagcal = instanceFactory((o) => instantiate(factory, o));
/** @type {Promise<any> | null} */
let api = null;
self.onmessage = async (e) => {
  // The first message may carry createMagcal() options: {init: {wasmUrl | wasmBinary}}.
  if (e.data && e.data.init !== undefined) {
    api = createMagcal(e.data.init);
    api.catch(() => {});
    return;
  }
  api ??= createMagcal();
  self.postMessage(await handle(api, e.data));
};
