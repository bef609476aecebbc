/**
 * Every binding call of an instance goes through guarded(): the one place
 * that turns a wasm trap into a MagcalError.
 * @module magcal/guarded
 */
import { MagcalError } from './errors.js';

/**
 * Wraps every binding call: a wasm trap (out of memory past the heap cap, or
 * a bug) leaves the module unusable, so it is reported once as a MagcalError
 * and the instance is marked broken; createMagcal() then loads a fresh one.
 * @param {{broken: boolean}} state
 * @param {() => any} fn
 */
export function guarded(state, fn) {
  if (state.broken) throw new MagcalError('INTERNAL', 'this magcal instance aborted earlier; call createMagcal() again');
  try {
    return fn();
  } catch (e) {
    if (e instanceof MagcalError) throw e;
    if (e instanceof WebAssembly.RuntimeError || /abort/i.test(String(e && e.message))) {
      state.broken = true;
      const oom = /memory|OOM|alloc/i.test(String(e.message));
      throw new MagcalError(oom ? 'OUT_OF_MEMORY' : 'INTERNAL', `wasm module aborted: ${e.message}`);
    }
    throw e;
  }
}
