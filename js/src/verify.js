/**
 * Verification of a calibration against a reference angle (an encoder, a
 * turntable, an integrated gyro with its bias removed): the calibrated roll
 * minus the reference, per azimuth and overall, as a deviation card (the
 * error in bins of the calibrated roll) and as the classic deviation
 * coefficients A + B sin r + C cos r + D sin 2r + E cos 2r fitted by least
 * squares. Pure JS (no wasm): h = K (h_m - b(psi)), roll = atan2(h_y, h_x),
 * as the core's apply_calibration.
 * @module magcal/verify
 */
import { MagcalError } from './errors.js';

const bad = (/** @type {string} */ m) => { throw new MagcalError('INVALID_ARGUMENT', m); };
const RAD = Math.PI / 180;

/** An angle difference wrapped to (-180, 180] degrees. @param {number} d */
export const wrapDeg = (d) => d - 360 * Math.ceil((d - 180) / 360);

/** @param {unknown} v @param {string} name */
function column(v, name) {
  const a = /** @type {any} */ (v);
  if (!a || typeof a.length !== 'number' || typeof a === 'string') bad(`${name} must be an array of numbers`);
  return /** @type {ArrayLike<number>} */ (a);
}

/**
 * Circular mean of angles (degrees) or NaN for none.
 * @param {number[]} s sums [sin, cos] @returns {number}
 */
const circMean = (s) => (s[0] === 0 && s[1] === 0 ? NaN : Math.atan2(s[0], s[1]) / RAD);

/**
 * Statistics of one group of errors: the mean offset (circular), and the
 * RMS and largest magnitude of the errors after the zero, and raw.
 */
class Group {
  constructor() {
    this.count = 0;
    this.sc = [0, 0];
    this.sum2 = 0;
    this.max = 0;
    this.raw2 = 0;
    this.rawMax = 0;
  }

  /** @param {number} e raw error @param {number} r error after the zero */
  add(e, r) {
    this.count++;
    this.sc[0] += Math.sin(e * RAD);
    this.sc[1] += Math.cos(e * RAD);
    this.sum2 += r * r;
    this.max = Math.max(this.max, Math.abs(r));
    this.raw2 += e * e;
    this.rawMax = Math.max(this.rawMax, Math.abs(e));
  }

  result() {
    const n = this.count;
    return {
      count: n, meanDeg: circMean(this.sc), rmsDeg: n ? Math.sqrt(this.sum2 / n) : NaN, maxDeg: n ? this.max : NaN,
      rawRmsDeg: n ? Math.sqrt(this.raw2 / n) : NaN, rawMaxDeg: n ? this.rawMax : NaN,
    };
  }
}

/**
 * Least squares of y on [1, sin t, cos t, sin 2t, cos 2t]: the normal
 * equations (5x5, accumulated) by Gaussian elimination with partial
 * pivoting; null when singular (the rolls do not span enough of a turn).
 * @param {number[][]} ata @param {number[]} aty
 */
function solve5(ata, aty) {
  const n = 5;
  const a = ata.map((row, i) => [...row, aty[i]]);
  const scale = Math.max(...a.map((r, i) => Math.abs(r[i])));
  for (let c = 0; c < n; c++) {
    let p = c;
    for (let r = c + 1; r < n; r++) if (Math.abs(a[r][c]) > Math.abs(a[p][c])) p = r;
    if (!(Math.abs(a[p][c]) > 1e-9 * scale)) return null;
    [a[c], a[p]] = [a[p], a[c]];
    for (let r = c + 1; r < n; r++) {
      const f = a[r][c] / a[c][c];
      for (let k = c; k <= n; k++) a[r][k] -= f * a[c][k];
    }
  }
  const x = new Array(n).fill(0);
  for (let r = n - 1; r >= 0; r--) {
    let s = a[r][n];
    for (let k = r + 1; k < n; k++) s -= a[r][k] * x[k];
    x[r] = s / a[r][r];
  }
  return x;
}

/**
 * Verifies a calibration against a reference angle.
 *
 * error_i = wrap(roll_i - reference_i) in (-180, 180], roll_i the calibrated
 * roll. `meanDeg` is the circular mean of the errors (the mounting offset
 * between sensor and reference); `rmsDeg` and `maxDeg` are of the errors
 * after the zero (`zero`: 'overall' removes the overall mean offset, the
 * default; 'azimuth' each azimuth's own, for a reference re-zeroed at each
 * azimuth such as a gyro integrated per run; 'none' nothing, for a reference
 * aligned with the sensor's zero); `rawRmsDeg`/`rawMaxDeg` are without a zero.
 * The deviation card bins the errors by the calibrated roll (the reading, as
 * a compass card is read) into `bins` bins over [0, 360). The coefficients
 * are fitted to the errors (the overall mean plus the error after the zero)
 * as a function of the calibrated roll r.
 *
 * @param {import('../index.d.ts').Calibration} calibration K, b and an optional azimuthOffset
 * @param {{x: ArrayLike<number>, y: ArrayLike<number>, azimuthDeg?: ArrayLike<number>}} samples
 *   raw samples; azimuthDeg groups them (and is the heading for an azimuth offset)
 * @param {ArrayLike<number>} reference the reference angle of each sample, degrees
 *   (any range: unwrapped encoder or gyro angles are fine)
 * @param {{bins?: number, zero?: 'overall' | 'azimuth' | 'none', referenceScale?: number,
 *   referenceOffsetDeg?: number, headingDeg?: number}} [options]
 *   reference angle = referenceScale * reference + referenceOffsetDeg (scale -1 for a
 *   reference turning the other way, 360/counts for raw encoder counts); headingDeg
 *   overrides the azimuth column as the heading for an azimuth offset
 */
export function verify(calibration, samples, reference, options = {}) {
  if (!calibration || typeof calibration !== 'object') bad('verify needs a calibration (K, b)');
  const K = /** @type {any} */ (calibration).K, b = /** @type {any} */ (calibration).b;
  const ok2 = (/** @type {any} */ v) => v && v.length === 2 && Number.isFinite(v[0]) && Number.isFinite(v[1]);
  if (!K || !ok2(K[0]) || !ok2(K[1]) || !ok2(b)) bad('calibration.K must be 2x2 and calibration.b 2 finite numbers');
  if (!samples || typeof samples !== 'object') bad('verify needs samples {x, y, azimuthDeg?}');
  const x = column(samples.x, 'samples.x'), y = column(samples.y, 'samples.y');
  const ref = column(reference, 'reference');
  const az = samples.azimuthDeg === undefined ? null : column(samples.azimuthDeg, 'samples.azimuthDeg');
  const n = x.length;
  if (y.length !== n || ref.length !== n || (az && az.length !== n))
    bad(`samples.x, samples.y${az ? ', samples.azimuthDeg' : ''} and reference must have the same length (${[x.length, y.length, ...(az ? [az.length] : []), ref.length].join(', ')})`);
  const o = options || {};
  const bins = o.bins ?? 12;
  if (!Number.isSafeInteger(bins) || bins < 1 || bins > 3600) bad(`options.bins must be an integer in [1, 3600], got ${String(o.bins)}`);
  const zero = o.zero ?? 'overall';
  if (!['overall', 'azimuth', 'none'].includes(zero)) bad(`options.zero must be 'overall', 'azimuth' or 'none', got ${String(o.zero)}`);
  const scale = o.referenceScale ?? 1, offset = o.referenceOffsetDeg ?? 0;
  if (!Number.isFinite(scale) || scale === 0) bad(`options.referenceScale must be a finite non-zero number, got ${String(o.referenceScale)}`);
  if (!Number.isFinite(offset)) bad(`options.referenceOffsetDeg must be finite, got ${String(o.referenceOffsetDeg)}`);
  const heading = o.headingDeg;
  if (heading !== undefined && !Number.isFinite(heading)) bad(`options.headingDeg must be finite, got ${String(heading)}`);
  const off = /** @type {any} */ (calibration).azimuthOffset || null;

  // Calibrated roll and raw error of every usable sample.
  const roll = new Float64Array(n).fill(NaN), err = new Float64Array(n).fill(NaN);
  /** @type {number[]} */
  const used = [];
  /** @type {Map<number, {sc: number[], idx: number[]}>} */
  const byAz = new Map();
  let skipped = 0;
  const sc = [0, 0];
  for (let i = 0; i < n; i++) {
    const a = az ? az[i] : NaN;
    const psi = heading ?? a;
    let bx = b[0], by = b[1];
    if (off && Number.isFinite(psi)) {
      const c = Math.cos(psi * RAD), s = Math.sin(psi * RAD);
      bx += off.m[0] * c + off.n[0] * s;
      by += off.m[1] * c + off.n[1] * s;
    }
    const dx = x[i] - bx, dy = y[i] - by;
    const hx = K[0][0] * dx + K[0][1] * dy, hy = K[1][0] * dx + K[1][1] * dy;
    const r = Math.atan2(hy, hx) / RAD;
    const e = wrapDeg(r - (scale * ref[i] + offset));
    if (!Number.isFinite(e)) {
      skipped++;
      continue;
    }
    roll[i] = r;
    err[i] = e;
    used.push(i);
    sc[0] += Math.sin(e * RAD), sc[1] += Math.cos(e * RAD);
    const key = Number.isFinite(a) ? a : NaN;
    let g = byAz.get(key);
    if (!g) byAz.set(key, (g = { sc: [0, 0], idx: [] }));
    g.sc[0] += Math.sin(e * RAD), g.sc[1] += Math.cos(e * RAD);
    g.idx.push(i);
  }
  if (used.length === 0) throw new MagcalError('TOO_FEW_SAMPLES', `no sample with a finite calibrated roll and reference (${n} given)`);
  const mean = circMean(sc);
  const width = 360 / bins;
  const overall = new Group();
  const card = Array.from({ length: bins }, () => new Group());
  const ata = Array.from({ length: 5 }, () => new Array(5).fill(0)), aty = new Array(5).fill(0);
  /** @type {{azimuthDeg: number | null, count: number, meanDeg: number, rmsDeg: number, maxDeg: number, rawRmsDeg: number, rawMaxDeg: number}[]} */
  const azimuths = [];
  const fitY = new Float64Array(n);
  for (const [a, g] of byAz) {
    const z = zero === 'none' ? 0 : zero === 'azimuth' ? circMean(g.sc) : mean;
    const group = new Group();
    for (const i of g.idx) {
      const e = err[i];
      const r = wrapDeg(e - z);
      group.add(e, r);
      overall.add(e, r);
      const t = roll[i] - 360 * Math.floor(roll[i] / 360);
      card[Math.min(bins - 1, Math.floor(t / width))].add(e, r);
      // The fitted quantity: the error unwrapped around the overall mean
      // (with per-azimuth zeros, the overall mean plus the residual).
      const d = zero === 'azimuth' ? mean + r : mean + wrapDeg(e - mean);
      fitY[i] = d;
      const rr = roll[i] * RAD;
      const f = [1, Math.sin(rr), Math.cos(rr), Math.sin(2 * rr), Math.cos(2 * rr)];
      for (let p = 0; p < 5; p++) {
        aty[p] += f[p] * d;
        for (let q = 0; q < 5; q++) ata[p][q] += f[p] * f[q];
      }
    }
    azimuths.push({ azimuthDeg: Number.isNaN(a) ? null : a, ...group.result() });
  }
  const coef = solve5(ata, aty);
  let residual = NaN;
  if (coef) {
    let s2 = 0;
    for (const i of used) {
      const rr = roll[i] * RAD;
      const f = coef[0] + coef[1] * Math.sin(rr) + coef[2] * Math.cos(rr) + coef[3] * Math.sin(2 * rr) + coef[4] * Math.cos(2 * rr);
      s2 += (fitY[i] - f) ** 2;
    }
    residual = Math.sqrt(s2 / used.length);
  }
  return {
    samples: used.length,
    skipped,
    zero,
    overall: overall.result(),
    azimuths,
    card: card.map((g, k) => ({ fromDeg: k * width, toDeg: (k + 1) * width, ...g.result() })),
    coefficients: coef ? { A: coef[0], B: coef[1], C: coef[2], D: coef[3], E: coef[4] } : null,
    residualRmsDeg: residual,
    /** Per input sample: calibrated roll and raw error (NaN where skipped). */
    rollDeg: roll,
    errorDeg: err,
  };
}
