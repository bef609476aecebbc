// worker_threads entry: loads its own wasm instance and calibrates on request.
import { parentPort, workerData } from 'node:worker_threads';
import { createMagcal } from '../index.node.js';
import { handle } from './protocol.js';

const api = createMagcal(workerData?.init);
api.catch(() => {});
parentPort?.on('message', async (msg) => parentPort?.postMessage(await handle(api, msg)));
