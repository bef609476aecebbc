/**
 * The run-time re-centring tracker of the API (Magcal.createTracker): a
 * JS object over the binding's Tracker, freed by close(), `using`, or when
 * collected.
 * @module magcal/tracker
 */
import { MagcalError, check, invalid } from './errors.js';
import { limit, mergeOptions, toF64 } from './validate.js';
import { checkCalibration } from './calibration-input.js';
import { own, release } from './dispose.js';

/**
 * Two sample columns of equal length, within the per-call limit.
 * @param {any} x @param {any} y
 */
function sampleColumns(x, y) {
  const xs = toF64(x, 'samples.x'), ys = toF64(y, 'samples.y');
  if (xs.length !== ys.length) throw new MagcalError('SIZE_MISMATCH', `samples: x has ${xs.length} values, y has ${ys.length}`);
  limit(xs.length);
  return { xs, ys };
}

/**
 * Roll angles measured around a centre re-estimated as samples come
 * (default: a recursive circle fit; 'window': a windowed circle fit).
 * @param {any} mod the Embind module
 * @param {(fn: () => any) => any} call the instance's guarded call
 * @param {object} trackerDefaults the core's tracker defaults
 * @param {any} calibration @param {any} options
 */
export function createTracker(mod, call, trackerDefaults, calibration, options) {
  const cal = checkCalibration(mod, calibration);
  const o = mergeOptions(options, trackerDefaults, 'options');
  // Types here (mergeOptions), ranges and combinations in the core, as in every layer.
  check(mod.validateTrackerOptions(o));
  const t = call(() => new mod.Tracker(cal, o));
  let closed = false;
  const alive = () => {
    if (closed) invalid('this tracker was closed');
  };
  const tracker = {
    push(/** @type {any} */ x, /** @type {any} */ y) {
      alive();
      if (typeof x === 'number' && typeof y === 'number') return Float64Array.of(call(() => t.pushOne(x, y)));
      const { xs, ys } = sampleColumns(x, y);
      return call(() => t.pushColumns(xs, ys, undefined));
    },
    /** push(x, y) with the rolls written into `out` (a Float64Array of at least n); returns out. */
    pushInto(/** @type {any} */ x, /** @type {any} */ y, /** @type {any} */ out) {
      alive();
      const { xs, ys } = sampleColumns(x, y);
      if (!(out instanceof Float64Array) || out.length < xs.length) invalid(`out must be a Float64Array of at least ${xs.length} values`);
      call(() => t.pushColumns(xs, ys, out));
      return out;
    },
    smoothed() {
      alive();
      return call(() => t.smoothed());
    },
    finish() {
      alive();
      return call(() => t.finish());
    },
    get offset() {
      alive();
      return /** @type {[number, number]} */ (call(() => t.offset()));
    },
    get refits() {
      alive();
      return call(() => t.refits());
    },
    reset() {
      alive();
      call(() => t.reset());
    },
    /** Frees the wasm memory now (also `using`, or forgotten: when collected). Idempotent. */
    close() {
      if (!closed) release(tracker, t);
      closed = true;
    },
  };
  return own(tracker, t);
}
