/**
 * One wasm instance per loader and wasm source, created on first use and
 * shared: the module is compiled once per page or process however often
 * createMagcal() runs with the same options.
 * @module magcal/instance
 */
import { makeApi } from './core.js';
import { instanceKey, loaderOptions } from './loader.options.js';

/**
 * @param {(options: import('./loader.options.js').LoaderOptions) => Promise<any>} load
 * @returns {(options?: unknown) => Promise<any>} createMagcal
 */
export function instanceFactory(load) {
  /** @type {Map<unknown, Promise<any>>} */
  const pending = new Map();
  return async function createMagcal(options) {
    const o = loaderOptions(options);
    const key = instanceKey(o);
    const p = pending.get(key);
    if (p) {
      const api = await p.catch(() => null);
      if (api && !api.aborted) return api;
    }
    // First call, a failed load, or a module that trapped: (re)load.
    const next = load(o).then(makeApi);
    pending.set(key, next);
    return next;
  };
}
