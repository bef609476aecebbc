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
    return { id: msg.id, error: { code: err.code || 'INTERNAL', message: String(err.message || err) } };
  }
}

/**
 * Caller side: pairs replies with requests over any postMessage-style port.
 * @param {(msg: any) => void} post
 * @param {() => void} terminate
 */
export function client(post, terminate) {
  let next = 1;
  /** @type {Map<number, {resolve: (v: any) => void, reject: (e: any) => void}>} */
  const waiting = new Map();
  return {
    /** @param {any} reply */
    onReply(reply) {
      const w = waiting.get(reply.id);
      if (!w) return;
      waiting.delete(reply.id);
      if (reply.error) w.reject(new MagcalError(reply.error.code, reply.error.message));
      else w.resolve(reply.calibration);
    },
    /** @param {unknown} e */
    onFailure(e) {
      const err = new MagcalError('INTERNAL', `calibration worker failed: ${/** @type {any} */ (e)?.message ?? e}`);
      for (const w of waiting.values()) w.reject(err);
      waiting.clear();
    },
    api: {
      /** @param {unknown} sets @param {unknown} [options] */
      calibrate(sets, options) {
        const id = next++;
        return new Promise((resolve, reject) => {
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
