/**
 * Verification of a calibration against a reference angle (an encoder, a
 * turntable, an integrated gyro with its bias removed): the core's
 * magcal::verify through the wasm module (wasm/bind_verify.cpp): the
 * calibrated roll minus the reference per azimuth and overall, a deviation
 * card, the deviation coefficients A + B sin r + C cos r + D sin 2r + E cos 2r
 * and, with time stamps, the reference's lag. This file only checks types
 * and lengths; the numbers, the rules and the field names are the core's.
 * @module magcal/verify
 */
import { MagcalError, check, invalid } from './errors.js';
import { limit, mergeOptions, toF64 } from './validate.js';

/** An angle difference wrapped to (-180, 180] degrees (for display; verify() wraps in the core). @param {number} d */
export const wrapDeg = (d) => d - 360 * Math.ceil((d - 180) / 360);

const DEFAULTS = { bins: 12, zero: 'overall', referenceScale: 1, referenceOffsetDeg: 0, headingDeg: NaN, fitCorrection: false };

/**
 * @param {any} mod Embind module
 * @param {(fn: () => any) => any} call guarded caller
 * @param {{K: number[][], b: number[], azimuthOffset?: any}} cal a checked calibration
 * @param {any} samples {x, y, azimuthDeg?, t?}
 * @param {ArrayLike<number>} reference
 * @param {any} options
 * @param {'' | 'text' | 'json'} [format] also the core's text report or JSON (the CLI's)
 * @param {string} [input] @param {string} [referenceName] names for the text and JSON
 */
export function verifyWith(mod, call, cal, samples, reference, options, format = '', input = '', referenceName = '') {
  if (!samples || typeof samples !== 'object') invalid('verify needs samples {x, y, azimuthDeg?, t?}');
  const x = toF64(samples.x, 'samples.x'), y = toF64(samples.y, 'samples.y');
  const ref = toF64(reference, 'reference');
  const az = samples.azimuthDeg == null ? null : toF64(samples.azimuthDeg, 'samples.azimuthDeg');
  const t = samples.t == null ? null : toF64(samples.t, 'samples.t');
  const n = x.length;
  const lengths = [x.length, y.length, ...(az ? [az.length] : []), ...(t ? [t.length] : []), ref.length];
  if (lengths.some((l) => l !== n))
    throw new MagcalError('SIZE_MISMATCH', `samples.x, samples.y${az ? ', samples.azimuthDeg' : ''}${t ? ', samples.t' : ''} and reference must have the same length (${lengths.join(', ')})`);
  limit(n);
  const o = mergeOptions(options, DEFAULTS, 'options');
  if (!Number.isSafeInteger(o.bins)) invalid(`options.bins must be an integer in [1, 3600], got ${String(o.bins)}`);
  const r = check(call(() => mod.verify(cal, x, y, az, ref, t, o, format, input, referenceName)));
  return format ? { ...r.verification, text: r.text } : r.verification;
}
