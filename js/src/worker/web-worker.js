// Module Web Worker entry: loads its own wasm instance and calibrates on request.
import { createMagcal } from '../index.web.js';
import { handle } from './protocol.js';

const api = createMagcal();
self.onmessage = async (e) => self.postMessage(await handle(api, e.data));
