/**
 * One wasm instance per loader, created on first use and shared: the module
 * is compiled once per page or process however often createMagcal() runs.
 * @module magcal/instance
 */
import { makeApi } from './core.js';

/**
 * @param {() => Promise<any>} load
 * @returns {() => Promise<any>} createMagcal
 */
export function instanceFactory(load) {
  /** @type {Promise<any> | null} */
  let pending = null;
  return async function createMagcal() {
    if (pending) {
      const api = await pending.catch(() => null);
      if (api && !api.aborted) return api;
    }
    // First call, a failed load, or a module that trapped: (re)load.
    pending = load().then(makeApi);
    return pending;
  };
}
