/**
 * Calibration off the main thread in Node (worker_threads), so that a long
 * calibration does not block an event loop serving other work.
 * @module magcal/worker (Node)
 */
import { Worker } from 'node:worker_threads';
import { calibrateOnce, client } from './worker/protocol.js';
import { loaderOptions } from './loader.options.js';
import { invalid } from './errors.js';
import { loadFailed } from './load-error.js';
import { fileURLToPath } from 'node:url';

/**
 * Starts a worker with its own wasm instance; reuse it for many calls and
 * terminate() it when done. Sample arrays are copied to the worker (structured
 * clone), so the caller's arrays stay usable.
 * Options say where the worker's wasm comes from (wasmUrl, wasmBinary; see
 * createMagcal()); locateFile cannot cross to a thread.
 * @param {{wasmUrl?: string | URL, wasmBinary?: ArrayBuffer | Uint8Array, workerUrl?: string | URL}} [options]
 * @returns {{calibrate: (sets: unknown, options?: unknown) => Promise<any>, terminate: () => void}}
 */
export function createCalibrationWorker(options) {
  const { workerUrl, ...rest } = options && typeof options === 'object' ? /** @type {any} */ (options) : { options };
  const init = loaderOptions(options == null ? undefined : rest.options === undefined ? rest : options);
  if (init.locateFile) invalid('worker options: locateFile cannot cross to a worker thread; give wasmUrl or wasmBinary');
  const script = workerUrl ?? new URL('./worker/node-worker.js', import.meta.url);
  const w = new Worker(script, { workerData: { init } });
  // Referenced only while a request is pending: an idle worker never keeps
  // the process alive, a busy one does.
  let pending = 0;
  const post = (/** @type {any} */ m) => {
    if (pending++ === 0) w.ref();
    w.postMessage(m);
  };
  const c = client(post, () => void w.terminate());
  w.on('message', (r) => {
    c.onReply(r);
    if (--pending === 0) w.unref();
  });
  w.on('error', (/** @type {any} */ e) => c.onFailure(['ERR_MODULE_NOT_FOUND', 'MODULE_NOT_FOUND', 'ENOENT'].includes(e?.code)
    ? loadFailed('the calibration worker script', script instanceof URL && script.protocol === 'file:' ? fileURLToPath(script) : String(script), e.message,
      'createCalibrationWorker({ workerUrl }) / calibrateInWorker(sets, options, { workerUrl })')
    : e));
  w.on('exit', (code) => c.onFailure(new Error(`worker exited with code ${code}`), true));
  w.unref();
  return c.api;
}

/**
 * One calibration in a fresh worker thread; resolves to what calibrate() returns.
 * @param {unknown} sets @param {unknown} [options] @param {any} [workerOptions]
 * @returns {Promise<any>}
 */
export function calibrateInWorker(sets, options, workerOptions) {
  return calibrateOnce(() => createCalibrationWorker(workerOptions), sets, options);
}
