/**
 * Shapes of what callers hand back to the API (a calibration, an ellipse,
 * a parser's line counts), checked before they cross to the wasm module;
 * their values are the core's to check.
 * @module magcal/calibration-input
 */
import { check, invalid } from './errors.js';
import { toFinite } from './validate.js';

/**
 * @param {any} K @param {string} name
 * @returns {number[][]}
 */
function checkMat2(K, name) {
  if (!Array.isArray(K) || K.length !== 2) invalid(`${name} must be [[k11, k12], [k21, k22]]`);
  return K.map((row, r) => {
    if (!Array.isArray(row) || row.length !== 2) invalid(`${name}[${r}] must be an array of 2 numbers`);
    return row.map((v, c) => toFinite(v, `${name}[${r}][${c}]`));
  });
}

/**
 * @param {any} v @param {string} name
 * @returns {number[]}
 */
function checkVec2(v, name) {
  if (!Array.isArray(v) || v.length !== 2) invalid(`${name} must be an array of 2 numbers`);
  return v.map((e, i) => toFinite(e, `${name}[${i}]`));
}

/**
 * @param {any} e @param {string} name
 */
export function checkEllipse(e, name) {
  if (e === null || typeof e !== 'object') invalid(`${name} must be an ellipse (a fitEllipse() result)`);
  return {
    centre: checkVec2(e.centre, `${name}.centre`),
    semiMajor: toFinite(e.semiMajor, `${name}.semiMajor`),
    semiMinor: toFinite(e.semiMinor, `${name}.semiMinor`),
    angleDeg: toFinite(e.angleDeg, `${name}.angleDeg`),
  };
}

/**
 * A roll correction's shape (null or {order, constantDeg, sinDeg, cosDeg},
 * each list `order` numbers); its values are the core's to check.
 * @param {any} c
 */
function checkCorrection(c) {
  if (c == null) return null;
  if (typeof c !== 'object') invalid('calibration.correction must be null or {order, constantDeg, sinDeg, cosDeg}');
  if (!Number.isInteger(c.order) || c.order < 0) invalid(`calibration.correction.order must be a whole number >= 0, got ${c.order}`);
  const list = (/** @type {any} */ v, /** @type {string} */ name) => {
    if (!Array.isArray(v) || v.length !== c.order || !v.every((x) => typeof x === 'number'))
      invalid(`calibration.correction.${name} must be an array of ${c.order} numbers`);
    return v.slice();
  };
  if (typeof c.constantDeg !== 'number') invalid('calibration.correction.constantDeg must be a number');
  return { order: c.order, constantDeg: c.constantDeg, sinDeg: list(c.sinDeg, 'sinDeg'), cosDeg: list(c.cosDeg, 'cosDeg') };
}

/**
 * The calibration as the bindings read it: its shape checked here, its
 * values by the core's rule (magcal::validate: finite, within the sample
 * limit, K well conditioned), the same rule the C API and the JSON reader apply.
 * @param {any} mod the Embind module
 * @param {any} calibration
 */
export function checkCalibration(mod, calibration) {
  if (calibration === null || typeof calibration !== 'object') invalid('calibration must be an object with K and b');
  const off = calibration.azimuthOffset;
  const cal = {
    K: checkMat2(calibration.K, 'calibration.K'),
    b: checkVec2(calibration.b, 'calibration.b'),
    azimuthOffset: off == null ? null : { m: checkVec2(off.m, 'calibration.azimuthOffset.m'), n: checkVec2(off.n, 'calibration.azimuthOffset.n') },
    correction: checkCorrection(calibration.correction),
  };
  check(mod.validateCalibration(cal));
  return cal;
}

/**
 * A parser's line counts (StreamParser.counts), checked.
 * @param {any} input
 */
export function checkLineCounts(input) {
  if (input === null || typeof input !== 'object') invalid('input must be the parser\'s counts {lines, samples, skipped, unselected, header, rejected}');
  const out = {};
  // unselected (lines outside the row or time selection) may be absent: 0.
  for (const k of ['lines', 'samples', 'skipped', 'unselected', 'header', 'rejected']) {
    const v = k === 'unselected' && input[k] === undefined ? 0 : input[k];
    if (!Number.isSafeInteger(v) || v < 0) invalid(`input.${k} must be a non-negative integer, got ${v}`);
    out[k] = v;
  }
  if (out.samples + out.skipped + out.unselected + out.header + out.rejected !== out.lines)
    invalid(`input counts do not add up: ${out.samples} + ${out.skipped} + ${out.unselected} + ${out.header} + ${out.rejected} != ${out.lines} lines`);
  // How the lines were read, as the parser reports it; the core takes its
  // own format names and reads anything else as "not known".
  if (input.format != null) {
    if (typeof input.format !== 'string') invalid(`input.format must be a format name or null, got ${typeof input.format}`);
    out.format = input.format;
  }
  return out;
}
