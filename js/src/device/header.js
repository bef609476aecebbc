/**
 * A calibration as a complete C header for firmware: include guard, K and
 * b (h = K (h_m - b)), the azimuth offset model when there is one
 * (b(psi) = b + m cos psi + n sin psi), the roll correction (order 0 when
 * there is none; the terms in arrays of the core's largest order, zero past
 * the order), and provenance (date, method, grade, calibration id). The
 * K/b lines are calibrationHeader()'s.
 * @module magcal/device/header
 */
import { MagcalError } from '../errors.js';
import { calibrationHeader } from '../capture/export.js';
import { calibrationId, MAX_CORRECTION_ORDER } from './protocol.js';

/** @param {number} v */
const lit = (v) => {
  if (!Number.isFinite(v)) throw new MagcalError('INVALID_ARGUMENT', `calibration holds a non-finite value (${v})`);
  const s = String(v);
  return /[.eE]/.test(s) ? s : `${s}.0`;
};
/** Text safe inside a C comment and a string literal. @param {unknown} s */
const safe = (s) => String(s).replace(/[^\x20-\x7e]/g, '?').replace(/\*\//g, '* /').replace(/["\\]/g, "'");

/** The correction's lines: order, C0 and the sine and cosine terms, zero-padded to `max` terms. */
function correctionLines(/** @type {string} */ p, /** @type {any} */ c, /** @type {number} */ max) {
  const order = c?.order ?? 0;
  const terms = (/** @type {number[]} */ v) => Array.from({ length: max }, (_, k) => lit(k < order ? v[k] : 0)).join(', ');
  return [
    '/* Roll correction, degrees: corrected roll = roll - (C0 + sum_{k=1..ORDER} SIN[k-1] sin(k roll) + COS[k-1] cos(k roll)),',
    ' * roll the calibrated roll atan2(h_y, h_x); ORDER 0: none. */',
    `#define ${p}_CORRECTION_ORDER ${order}`,
    `static const double ${p}_CORRECTION_C0 = ${lit(order ? c.constantDeg : 0)};`,
    `static const double ${p}_CORRECTION_SIN[${max}] = {${terms(c?.sinDeg)}};`,
    `static const double ${p}_CORRECTION_COS[${max}] = {${terms(c?.cosDeg)}};`,
  ];
}

/**
 * @param {{K: number[][], b: number[], azimuthOffset?: {m: number[], n: number[]} | null,
 *   correction?: {order: number, constantDeg: number, sinDeg: number[], cosDeg: number[]} | null,
 *   options?: {method?: string, fit?: string}, report?: {quality?: {grade?: string}, outputRadius?: number}}} cal
 * @param {{prefix?: string, id?: string, date?: Date | string}} [options]
 *   prefix: C name prefix (default MAGCAL); id: default calibrationId(cal); date: default now (ISO 8601 UTC)
 * @returns {string}
 */
export function calibrationHeaderFile(cal, options = {}) {
  const p = options.prefix ?? 'MAGCAL';
  const body = calibrationHeader(cal, { prefix: p }).split('\n').slice(1).join('\n');
  const id = options.id ?? calibrationId(cal);
  const d = options.date ?? new Date();
  const date = typeof d === 'string' ? d : d.toISOString().replace(/\.\d{3}Z$/, 'Z');
  const method = cal.options ? `${cal.options.method ?? '?'}${cal.options.fit ? ` / ${cal.options.fit} fit` : ''}` : 'unknown';
  const grade = cal.report?.quality?.grade ?? 'unknown';
  const guard = `${p}_CALIBRATION_H`;
  const off = cal.azimuthOffset;
  return [
    `#ifndef ${guard}`,
    `#define ${guard}`,
    '/* Magnetometer calibration (magcal): h = K (h_m - b), h_m in the input unit (ADC counts).',
    off ? ' * With the azimuth offset model: b(psi) = B + M cos(psi) + N sin(psi), psi the heading.' : ' * No azimuth offset model (b does not depend on the heading).',
    ` * Calibration id ${safe(id)}, ${safe(date)}, method ${safe(method)}, grade ${safe(grade)}. */`,
    `#define ${p}_CALIBRATION_ID "${safe(id)}"`,
    `#define ${p}_CALIBRATION_DATE "${safe(date)}"`,
    `#define ${p}_CALIBRATION_METHOD "${safe(method)}"`,
    `#define ${p}_CALIBRATION_GRADE "${safe(grade)}"`,
    body.trimEnd(),
    `#define ${p}_HAS_AZIMUTH_OFFSET ${off ? 1 : 0}`,
    `static const double ${p}_M[2] = {${off ? `${lit(off.m[0])}, ${lit(off.m[1])}` : '0.0, 0.0'}};`,
    `static const double ${p}_N[2] = {${off ? `${lit(off.n[0])}, ${lit(off.n[1])}` : '0.0, 0.0'}};`,
    ...correctionLines(p, cal.correction, MAX_CORRECTION_ORDER),
    ...(Number.isFinite(cal.report?.outputRadius) ? [`static const double ${p}_EXPECTED_RADIUS = ${lit(/** @type {number} */ (cal.report?.outputRadius))};`] : []),
    `#endif /* ${guard} */`,
    '',
  ].join('\n');
}
