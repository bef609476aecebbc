/**
 * The module an instance loads on demand (the simulator's, which also
 * holds verify): a page that never simulates does not download it. A trap
 * in it leaves only that module unusable; the next load() loads a fresh one.
 * @module magcal/on-demand
 */
import { MagcalError } from './errors.js';
import { guarded } from './guarded.js';

/**
 * @param {(() => Promise<any>) | undefined} loadSim loads the module; absent
 *   in a web worker's instance, which has the main module only
 */
export function onDemandModule(loadSim) {
  let sim = /** @type {any} */ (null);
  let simState = { broken: false };
  /** @type {Promise<void> | null} */
  let simLoading = null;
  return {
    get loaded() {
      return sim !== null;
    },
    /** The loaded module, or INVALID_ARGUMENT saying how to load it. @param {string} what */
    require(what) {
      if (!sim)
        throw new MagcalError('INVALID_ARGUMENT', loadSim
          ? `${what} is in the module loaded on demand, which is not loaded yet: await magcal.loadSimulator() first (or createMagcal({ simulator: 'atStart' }))`
          : `${what} is not available in this instance (a worker loads the main module only)`);
      return sim;
    },
    /** A guarded call into the module. @param {() => any} fn */
    call(fn) {
      try {
        return guarded(simState, fn);
      } finally {
        if (simState.broken) {
          sim = null;
          simLoading = null;
          simState = { broken: false };
        }
      }
    },
    /** Loads the module once; later calls resolve at once. */
    load() {
      if (!loadSim) return Promise.reject(new MagcalError('INVALID_ARGUMENT', 'the simulator is not available in this instance (a worker loads the main module only)'));
      if (!simLoading)
        simLoading = loadSim().then(
          (m) => {
            sim = m;
          },
          (e) => {
            simLoading = null;
            // The loaders name the URL and the option (LOAD_FAILED); anything else is wrapped.
            if (e instanceof MagcalError) throw e;
            throw new MagcalError('LOAD_FAILED', `magcal: cannot load the simulator's module (dist/magcal_sim.mjs): ${e && e.message}`);
          },
        );
      return simLoading;
    },
  };
}
