/**
 * Magcal.apply: h = K (h_m - b) and the roll angle for sample columns.
 * @module magcal/apply
 */
import { MagcalError, check, invalid } from './errors.js';
import { limit, mergeOptions, toF64 } from './validate.js';
import { checkCalibration } from './calibration-input.js';

/**
 * Owned Float64Arrays, or with options.out = {x, y, rollDeg} (Float64Arrays
 * of at least n) written there instead (no fresh arrays: reuse them across
 * blocks).
 * @param {any} mod the Embind module
 * @param {(fn: () => any) => any} call the instance's guarded call
 * @param {any} calibration @param {any} x @param {any} y @param {any} options
 */
export function applyCalibration(mod, call, calibration, x, y, options) {
  const cal = checkCalibration(mod, calibration);
  const hasOut = options !== null && typeof options === 'object' && !Array.isArray(options) && options.out !== undefined;
  const o = mergeOptions(hasOut ? { ...options, out: undefined } : options, { headingDeg: NaN }, 'options');
  // x and y cross as they are (no interleaving in JS) and the result as
  // one array [x..., y..., roll...]: one copy out instead of three.
  const xs = toF64(x, 'samples.x'), ys = toF64(y, 'samples.y');
  if (xs.length !== ys.length) throw new MagcalError('SIZE_MISMATCH', `samples: x has ${xs.length} values, y has ${ys.length}`);
  limit(xs.length);
  const n = xs.length;
  if (hasOut) {
    const out = options.out;
    if (out === null || typeof out !== 'object') invalid('options.out must be {x, y, rollDeg} (Float64Arrays)');
    for (const k of ['x', 'y', 'rollDeg'])
      if (!(out[k] instanceof Float64Array) || out[k].length < n) invalid(`options.out.${k} must be a Float64Array of at least ${n} values`);
    const r = call(() => mod.apply(cal, xs, ys, o.headingDeg, out));
    if (r !== undefined) check(r);
    return out;
  }
  const r = call(() => mod.apply(cal, xs, ys, o.headingDeg, undefined));
  if (!(r instanceof Float64Array)) check(r);
  return { x: r.subarray(0, n), y: r.subarray(n, 2 * n), rollDeg: r.subarray(2 * n, 3 * n) };
}
