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
 * @param {(options: import('./loader.options.js').LoaderOptions) => Promise<any>} [loadSim] loads the simulator's module (none: simulate() is not available)
 * @returns {(options?: unknown) => Promise<any>} createMagcal
 */
export function instanceFactory(load, loadSim) {
  /** @type {Map<unknown, Promise<any>>} */
  const pending = new Map();
  return async function createMagcal(options) {
    const o = loaderOptions(options);
    const key = instanceKey(o);
    const p = pending.get(key);
    let api = p ? await p.catch(() => null) : null;
    if (!api || api.aborted) {
      // First call, a failed load, or a module that trapped: (re)load.
      const next = load(o).then((mod) => makeApi(mod, loadSim && (() => loadSim(o))));
      pending.set(key, next);
      api = await next;
    }
    // The simulator's module is a second download that a page which only
    // calibrates never needs (and that some bundlers have broken): it loads
    // on loadSimulator() unless the caller asks for it at start.
    if (loadSim && o.simulator === 'atStart') await api.loadSimulator();
    return api;
  };
}
