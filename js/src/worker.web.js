/**
 * Calibration in a module Web Worker, so a long calibration does not block
 * the page (`magcal/worker` in browsers). The worker script is resolved next
 * to this file, or given as `workerUrl` (a bundler's worker URL).
 * @module magcal/worker.web
 */
import { calibrateOnce, client } from './worker/protocol.js';
import { MagcalError, invalid } from './errors.js';
import { diagnose, loadFailed } from './load-error.js';

const PREBUNDLED_HINT = "a dev server that pre-bundles the package (Vite) moves the worker's entry away from its script: exclude magcal from pre-bundling (optimizeDeps: { exclude: ['magcal'] })";
/** Where the unbundled worker script is, for messages (see createCalibrationWorker). */
const DEFAULT_SCRIPT = './worker/web-worker.js';
// A bundler replaces import.meta.url by the source file's path when it is
// not inside a new URL('literal', ...) it can follow; kept apart so that it
// never sees an expression to make a module context of.
const here = import.meta.url;
/** The unbundled file's URL, or null inside a bundle (a file: path on an http page). @param {string} rel */
const beside = (rel) => {
  const u = new URL(rel, here);
  return u.protocol === 'file:' && globalThis.location?.protocol !== 'file:' ? null : u.href;
};

/**
 * What a worker's error event means. An exception inside the worker comes
 * as an ErrorEvent with its message and place; a script that could not be
 * fetched or parsed comes as a bare Event, so the URL is asked again for the
 * status.
 * @param {Event} e @param {string | null} url the script's URL (null: chosen by a bundler, unknown here)
 * @returns {Promise<MagcalError>}
 */
async function workerError(e, url) {
  const ev = /** @type {any} */ (e);
  if (ev.message) return new MagcalError('INTERNAL', `calibration worker (${ev.filename || url}:${ev.lineno ?? '?'}) failed: ${ev.message}`);
  if (url === null)
    return loadFailed('the calibration worker script', 'the URL the bundler gave it', 'the worker did not start (the browser gives no status for a worker script)',
      'createCalibrationWorker({ workerUrl }) / calibrateInWorker(sets, options, { workerUrl })', "check that the bundle emitted the worker from 'magcal/worker', or bundle 'magcal/worker/script' as an entry and pass its URL");
  const reason = await diagnose(url, 'script');
  return loadFailed('the calibration worker script', url, reason, 'createCalibrationWorker({ workerUrl }) / calibrateInWorker(sets, options, { workerUrl })',
    /HTML page/.test(reason) || /\/\.vite\/deps\//.test(url) ? PREBUNDLED_HINT : "a bundler emits it from 'magcal/worker/script'");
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
  // Only the new Worker(new URL(...)) below may spell the script's path: a
  // bundler takes any other new URL('./worker/...', import.meta.url) for an
  // asset and would emit the unbundled script a second time.
  const url = o.workerUrl !== undefined ? new URL(String(o.workerUrl), location.href).href : beside(DEFAULT_SCRIPT);
  const w = o.workerUrl !== undefined ? new Worker(url, { type: 'module' }) : new Worker(new URL('./worker/web-worker.js', import.meta.url), { type: 'module' });
  const c = client((m) => w.postMessage(m), () => w.terminate());
  w.onmessage = (e) => c.onReply(e.data);
  w.onerror = (e) => {
    e.preventDefault();
    c.onFailure(workerError(e, url));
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
