/**
 * Calibration in a module Web Worker, so a long calibration does not block
 * the page (`magcal/worker` in browsers). The worker script is resolved next
 * to this file, or given as `workerUrl` (a bundler's worker URL).
 * @module magcal/worker.web
 */
import { calibrateOnce, client } from './worker/protocol.js';
import { MagcalError, invalid } from './errors.js';
import { diagnose, loadFailed } from './load-error.js';

/**
 * What a worker's error event means. An exception inside the worker comes
 * as an ErrorEvent with its message and place; a script that could not be
 * fetched or parsed comes as a bare Event, so the URL is asked again for the
 * status.
 * @param {Event} e @param {string} url
 * @returns {Promise<MagcalError>}
 */
async function workerError(e, url) {
  const ev = /** @type {any} */ (e);
  if (ev.message) return new MagcalError('INTERNAL', `calibration worker (${ev.filename || url}:${ev.lineno ?? '?'}) failed: ${ev.message}`);
  return loadFailed('the calibration worker script', url, await diagnose(url, 'script'), 'createCalibrationWorker({ workerUrl }) / calibrateInWorker(sets, options, { workerUrl })',
    "a bundler emits it from 'magcal/worker/script'");
}

/**
 * @param {any} options
 * @returns {{init?: {wasmUrl?: string, wasmBinary?: ArrayBuffer | Uint8Array}, workerUrl?: string | URL}}
 */
function workerOptions(options) {
  if (options == null) return {};
  if (typeof options !== 'object') invalid('worker options must be an object');
  const { workerUrl, ...init } = options;
  for (const k of Object.keys(init))
    if (k !== 'wasmUrl' && k !== 'wasmBinary') invalid(`worker options: unknown option '${k}' (known: workerUrl, wasmUrl, wasmBinary; locateFile cannot cross to a worker)`);
  if (init.wasmUrl !== undefined) init.wasmUrl = String(init.wasmUrl);
  return { workerUrl, init: Object.keys(init).length ? init : undefined };
}

/**
 * Starts a Web Worker with its own wasm instance; reuse it, terminate() when done.
 * @param {{workerUrl?: string | URL, wasmUrl?: string | URL, wasmBinary?: ArrayBuffer | Uint8Array}} [options]
 * @returns {{calibrate: (sets: unknown, options?: unknown) => Promise<any>, terminate: () => void}}
 */
export function createCalibrationWorker(options) {
  const o = workerOptions(options);
  const url = o.workerUrl !== undefined ? new URL(String(o.workerUrl), location.href) : new URL('./worker/web-worker.js', import.meta.url);
  const w = o.workerUrl !== undefined ? new Worker(url, { type: 'module' }) : new Worker(new URL('./worker/web-worker.js', import.meta.url), { type: 'module' });
  const c = client((m) => w.postMessage(m), () => w.terminate());
  w.onmessage = (e) => c.onReply(e.data);
  w.onerror = (e) => {
    e.preventDefault();
    c.onFailure(workerError(e, url.href));
  };
  if (o.init) w.postMessage({ init: o.init });
  return c.api;
}

/**
 * One calibration in a fresh Web Worker; resolves to what calibrate() returns.
 * @param {unknown} sets @param {unknown} [options] @param {any} [workerOpts]
 * @returns {Promise<any>}
 */
export function calibrateInWorker(sets, options, workerOpts) {
  return calibrateOnce(() => createCalibrationWorker(workerOpts), sets, options);
}
