/**
 * Input checks that the type system of JS cannot make: the wasm side would
 * silently turn a string into NaN or a hole into 0, so wrong types are caught
 * here and named, before anything crosses the boundary.
 * @module magcal/validate
 */
import { MagcalError, invalid } from './errors.js';

/** Samples per call above which the 1 GB wasm heap could run out. */
export const MAX_SAMPLES_PER_CALL = 16 * 1024 * 1024;

const describe = (v) => (v === null ? 'null' : Array.isArray(v) ? 'array' : typeof v);

/**
 * Float64Array view of numeric input: a Float64Array is used as is (never
 * written to), other numeric typed arrays are converted, arrays must hold
 * only numbers and have no holes.
 * @param {unknown} v
 * @param {string} name used in messages, e.g. 'sets[2].x'
 * @returns {Float64Array}
 */
export function toF64(v, name) {
  if (v instanceof Float64Array) return v;
  if (ArrayBuffer.isView(v) && !(v instanceof DataView)) {
    if (v instanceof BigInt64Array || v instanceof BigUint64Array) invalid(`${name} must hold numbers, not BigInts`);
    return Float64Array.from(/** @type {any} */ (v));
  }
  if (!Array.isArray(v)) invalid(`${name} must be a Float64Array or an array of numbers, got ${describe(v)}`);
  const out = new Float64Array(v.length);
  for (let i = 0; i < v.length; i++) {
    if (!(i in v)) invalid(`${name}[${i}] is missing (sparse array)`);
    const e = v[i];
    if (typeof e !== 'number') invalid(`${name}[${i}] must be a number, got ${describe(e)}`);
    out[i] = e;
  }
  return out;
}

/**
 * A finite number (or the fallback when undefined).
 * @param {unknown} v @param {string} name @param {number} [fallback]
 * @returns {number}
 */
export function toFinite(v, name, fallback) {
  if (v === undefined && fallback !== undefined) return fallback;
  if (typeof v !== 'number' || !Number.isFinite(v)) invalid(`${name} must be a finite number, got ${describe(v)}`);
  return v;
}

/**
 * Interleaves x and y (same length) into one buffer.
 * @param {Float64Array} x @param {Float64Array} y @param {string} name
 * @returns {Float64Array}
 */
function interleave(x, y, name) {
  if (x.length !== y.length)
    throw new MagcalError('SIZE_MISMATCH', `${name}: x has ${x.length} values, y has ${y.length}`);
  const xy = new Float64Array(2 * x.length);
  for (let i = 0; i < x.length; i++) {
    xy[2 * i] = x[i];
    xy[2 * i + 1] = y[i];
  }
  return xy;
}

/**
 * Points given as interleaved [x0, y0, x1, y1, ...] or as {x, y}.
 * @param {unknown} p @param {string} name
 * @returns {Float64Array} interleaved
 */
export function toPoints(p, name) {
  if (p !== null && typeof p === 'object' && !Array.isArray(p) && !ArrayBuffer.isView(p)) {
    const o = /** @type {{x?: unknown, y?: unknown, xy?: unknown}} */ (p);
    if (o.xy !== undefined) return toPoints(o.xy, `${name}.xy`);
    if (o.x === undefined || o.y === undefined) invalid(`${name} must have x and y (or xy)`);
    return interleave(toF64(o.x, `${name}.x`), toF64(o.y, `${name}.y`), name);
  }
  const xy = toF64(p, name);
  if (xy.length % 2 !== 0)
    throw new MagcalError('SIZE_MISMATCH', `${name}: an interleaved array needs an even length, got ${xy.length}`);
  return xy;
}

/**
 * Non-negative integer counts.
 * @param {unknown} v @param {string} name
 * @returns {Float64Array}
 */
function toCounts(v, name) {
  const c = toF64(v, name);
  for (let i = 0; i < c.length; i++)
    if (!Number.isInteger(c[i]) || c[i] < 0) invalid(`${name}[${i}] must be a non-negative integer, got ${c[i]}`);
  return c;
}

/**
 * Normalises both accepted forms of calibrate()'s sets into one interleaved
 * buffer, the set sizes and the azimuths: what the binding takes.
 * @param {unknown} sets
 * @returns {{xy: Float64Array, counts: Float64Array, azimuths: Float64Array}}
 */
export function normaliseSets(sets) {
  if (Array.isArray(sets)) {
    const parts = [];
    const counts = new Float64Array(sets.length);
    const azimuths = new Float64Array(sets.length);
    /** @type {any[] | null} */
    let meta = null;
    let total = 0;
    for (let i = 0; i < sets.length; i++) {
      if (!(i in sets)) invalid(`sets[${i}] is missing (sparse array)`);
      const s = sets[i];
      if (s === null || typeof s !== 'object' || Array.isArray(s))
        invalid(`sets[${i}] must be an object {azimuthDeg, x, y}, got ${describe(s)}`);
      // NaN: the azimuth is unknown (a labelled set or a turn).
      azimuths[i] = Number.isNaN(s.azimuthDeg) ? NaN : toFinite(s.azimuthDeg, `sets[${i}].azimuthDeg`);
      const label = s.label ?? null, first = s.firstLine ?? 0, last = s.lastLine ?? 0;
      if (label !== null && typeof label !== 'string') invalid(`sets[${i}].label must be a string or null, got ${describe(label)}`);
      if (!Number.isSafeInteger(first) || !Number.isSafeInteger(last) || first < 0 || last < first)
        invalid(`sets[${i}].firstLine/lastLine must be line numbers with firstLine <= lastLine`);
      if (label !== null || first > 0) (meta ??= new Array(sets.length).fill(null))[i] = { label, firstLine: first, lastLine: last };
      const xy = toPoints(s, `sets[${i}]`);
      parts.push(xy);
      counts[i] = xy.length / 2;
      total += xy.length;
    }
    limit(total / 2);
    const xy = new Float64Array(total);
    let at = 0;
    for (const p of parts) {
      xy.set(p, at);
      at += p.length;
    }
    if (meta) meta = meta.map((m) => m ?? { label: null, firstLine: 0, lastLine: 0 });
    return { xy, counts, azimuths, meta };
  }
  if (sets === null || typeof sets !== 'object')
    invalid(`sets must be an array of {azimuthDeg, x, y} or {xy, counts, azimuthsDeg}, got ${describe(sets)}`);
  const o = /** @type {{xy?: unknown, counts?: unknown, azimuthsDeg?: unknown}} */ (sets);
  const xy = toPoints(o.xy, 'sets.xy');
  const counts = toCounts(o.counts, 'sets.counts');
  const azimuths = toF64(o.azimuthsDeg, 'sets.azimuthsDeg');
  if (counts.length !== azimuths.length)
    throw new MagcalError('SIZE_MISMATCH', `sets.counts has ${counts.length} entries, sets.azimuthsDeg has ${azimuths.length}`);
  for (let i = 0; i < azimuths.length; i++) toFinite(azimuths[i], `sets.azimuthsDeg[${i}]`);
  const sum = counts.reduce((a, b) => a + b, 0);
  if (2 * sum !== xy.length)
    throw new MagcalError('SIZE_MISMATCH', `sets.counts add up to ${sum} samples, sets.xy holds ${xy.length / 2}`);
  limit(sum);
  return { xy, counts, azimuths };
}

/**
 * Refuses inputs that would exhaust the capped wasm heap (which aborts the
 * module instead of failing one call).
 * @param {number} samples
 */
export function limit(samples) {
  if (samples > MAX_SAMPLES_PER_CALL)
    throw new MagcalError('LIMIT_EXCEEDED', `${samples} samples in one call; the limit is ${MAX_SAMPLES_PER_CALL}`);
}

/**
 * Rejects option keys that are not in `known` (a typo would otherwise be
 * ignored silently) and values of the wrong type.
 * @param {unknown} opts @param {Record<string, unknown>} defaults @param {string} name
 * @returns {Record<string, any>} defaults overridden by opts
 */
export function mergeOptions(opts, defaults, name) {
  if (opts === undefined || opts === null) return { ...defaults };
  if (typeof opts !== 'object' || Array.isArray(opts)) invalid(`${name} must be an object, got ${describe(opts)}`);
  const out = { ...defaults };
  for (const [k, v] of Object.entries(opts)) {
    if (v === undefined) continue;
    if (!(k in defaults)) invalid(`${name}: unknown option '${k}'`);
    const want = describe(defaults[k]);
    if (want === 'array') out[k] = Array.from(toF64(v, `${name}.${k}`));
    else if (describe(v) !== want) invalid(`${name}.${k} must be a ${want}, got ${describe(v)}`);
    else out[k] = v;
  }
  return out;
}
