/**
 * A calibration as C source, for firmware that applies it on the device.
 * @module magcal/capture/export
 */
import { MagcalError } from '../errors.js';

/** Shortest text that reads back as the same double (C's strtod agrees). @param {number} v */
const lit = (v) => {
  if (!Number.isFinite(v)) throw new MagcalError('INVALID_ARGUMENT', `calibration holds a non-finite value (${v})`);
  const s = String(v);
  return /[.eE]/.test(s) ? s : `${s}.0`;
};

/**
 * `static const double MAGCAL_K[2][2] = {...}; static const double MAGCAL_B[2] = {...};`
 * with h = K (h_m - b), at full double precision.
 * @param {{K: number[][], b: number[]}} calibration
 * @param {{prefix?: string}} [options] name prefix (default 'MAGCAL')
 * @returns {string}
 */
export function calibrationHeader(calibration, options = {}) {
  const { K, b } = calibration || /** @type {any} */ ({});
  if (!Array.isArray(K) || K.length !== 2 || !Array.isArray(b) || b.length !== 2)
    throw new MagcalError('INVALID_ARGUMENT', 'calibrationHeader needs a calibration with K (2x2) and b (2)');
  const p = options.prefix ?? 'MAGCAL';
  if (!/^[A-Za-z_]\w*$/.test(p)) throw new MagcalError('INVALID_ARGUMENT', `prefix must be a C identifier, got '${p}'`);
  return [
    '/* Magnetometer calibration (magcal): h = K (h_m - b), h_m in ADC counts. */',
    `static const double ${p}_K[2][2] = {{${lit(K[0][0])}, ${lit(K[0][1])}}, {${lit(K[1][0])}, ${lit(K[1][1])}}};`,
    `static const double ${p}_B[2] = {${lit(b[0])}, ${lit(b[1])}};`,
    '',
  ].join('\n');
}
