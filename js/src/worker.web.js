/**
 * Calibration in a module Web Worker, so a long calibration does not block
 * the page. The worker script is resolved next to this file.
 * @module magcal/worker.web
 */
import { calibrateOnce, client } from './worker/protocol.js';

/**
 * Starts a Web Worker with its own wasm instance; reuse it, terminate() when done.
 * @returns {{calibrate: (sets: unknown, options?: unknown) => Promise<any>, terminate: () => void}}
 */
export function createCalibrationWorker() {
  const w = new Worker(new URL('./worker/web-worker.js', import.meta.url), { type: 'module' });
  const c = client((m) => w.postMessage(m), () => w.terminate());
  w.onmessage = (e) => c.onReply(e.data);
  w.onerror = (e) => c.onFailure(e);
  return c.api;
}

/**
 * One calibration in a fresh Web Worker; resolves to what calibrate() returns.
 * @param {unknown} sets @param {unknown} [options]
 * @returns {Promise<any>}
 */
export function calibrateInWorker(sets, options) {
  return calibrateOnce(createCalibrationWorker, sets, options);
}
