/**
 * The message protocol shared by the Node and browser calibration workers:
 * request {id, sets, options}; reply {id, calibration} or {id, error: {code, message}}.
 * Errors cross as plain data and are rebuilt as MagcalError on the caller's side.
 * @module magcal/worker/protocol
 */
import { MagcalError } from '../errors.js';

/**
 * Runs one request inside the worker.
 * @param {Promise<any>} apiPromise
 * @param {{id: number, sets: unknown, options: unknown}} msg
 */
export async function handle(apiPromise, msg) {
  try {
    const api = await apiPromise;
    return { id: msg.id, calibration: api.calibrate(msg.sets, msg.options) };
  } catch (e) {
    const err = /** @type {any} */ (e);
    // A load failure's details (url, option, reason) are plain data and cross too.
    return { id: msg.id, error: { code: err.code || 'INTERNAL', message: String(err.message || err), details: err.code === 'LOAD_FAILED' ? err.details : undefined } };
  }
}

/**
 * Caller side: pairs replies with requests over any postMessage-style port.
 * @param {(msg: any) => void} post
 * @param {() => void} terminate
 */
export function client(post, terminate) {
  let next = 1;
  /** Once the worker failed, every call rejects with its error (a dead worker answers nothing). @type {MagcalError | null} */
  let failed = null;
  /** @type {Map<number, {resolve: (v: any) => void, reject: (e: any) => void}>} */
  const waiting = new Map();
  return {
    /** @param {any} reply */
    onReply(reply) {
      const w = waiting.get(reply.id);
      if (!w) return;
      waiting.delete(reply.id);
      // The worker's own createMagcal() names createMagcal's option; the caller set it on the worker.
      if (reply.error) w.reject(new MagcalError(reply.error.code, reply.error.code === 'LOAD_FAILED'
        ? reply.error.message.replace(/createMagcal\(\{ (\w+) \}\)/, 'the worker option $1 (createCalibrationWorker({ $1 }))') : reply.error.message, reply.error.details));
      else w.resolve(reply.calibration);
    },
    /**
     * @param {unknown} e an error, or a promise of one (the cause may take a request to find)
     * @param {boolean} [dead] the worker is gone (it exited, or its script never loaded)
     */
    async onFailure(e, dead = false) {
      const got = await e;
      const err = got instanceof MagcalError ? got : new MagcalError('INTERNAL', `calibration worker failed: ${/** @type {any} */ (got)?.message ?? got}`);
      if (dead || err.code === 'LOAD_FAILED') failed ??= err;
      for (const w of waiting.values()) w.reject(failed ?? err);
      waiting.clear();
    },
    api: {
      /** @param {unknown} sets @param {unknown} [options] */
      calibrate(sets, options) {
        const id = next++;
        return new Promise((resolve, reject) => {
          if (failed) return reject(failed);
          waiting.set(id, { resolve, reject });
          post({ id, sets, options });
        });
      },
      terminate() {
        terminate();
      },
    },
  };
}

/**
 * One calibration in a fresh worker made by `create`, terminated afterwards
 * whatever the outcome (shared by the Node and the browser entry).
 * @param {() => { calibrate: (s: unknown, o?: unknown) => Promise<any>, terminate: () => void }} create
 * @param {unknown} sets @param {unknown} [options]
 * @returns {Promise<any>}
 */
export async function calibrateOnce(create, sets, options) {
  const w = create();
  try {
    return await w.calibrate(sets, options);
  } finally {
    w.terminate();
  }
}
