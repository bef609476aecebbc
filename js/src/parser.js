/**
 * The core's incremental text parser: feed byte chunks split anywhere, get
 * columns of samples; unreadable lines are counted and reported by number.
 * @module magcal/parser
 */
import { MagcalError, check, invalid } from './errors.js';
import { mergeOptions } from './validate.js';
import { disposeSymbol } from './dispose.js';

const encoder = new TextEncoder();

// A parser the caller forgot to finish()/close() is freed when collected.
const registry = typeof FinalizationRegistry === 'function'
  ? new FinalizationRegistry((/** @type {any} */ p) => { try { p.delete(); } catch { /* already freed */ } })
  : null;

/**
 * @param {unknown} v @param {string} name
 * @returns {string | number | undefined}
 */
function column(v, name) {
  if (v === undefined || v === null) return undefined;
  if (typeof v === 'string' && v.length > 0) return v;
  if (typeof v === 'number' && Number.isInteger(v) && v >= 0) return v;
  return invalid(`${name} must be a column name or a 0-based column index, got ${String(v)}`);
}

/**
 * @param {unknown} chunk
 * @returns {Uint8Array}
 */
function bytesOf(chunk) {
  if (chunk instanceof Uint8Array) return chunk;
  if (typeof chunk === 'string') return encoder.encode(chunk);
  if (chunk instanceof ArrayBuffer) return new Uint8Array(chunk);
  if (ArrayBuffer.isView(chunk)) return new Uint8Array(chunk.buffer, chunk.byteOffset, chunk.byteLength);
  return invalid(`feed() takes a Uint8Array, ArrayBuffer or string, got ${chunk === null ? 'null' : typeof chunk}`);
}

/** @param {any} r */
const batchOf = (r) => ({ count: r.count, x: r.x, y: r.y, azimuthDeg: r.azimuthDeg, t: r.t, reference: r.reference, line: r.line, label: r.label });

/**
 * A selection [first, last]: either end a number or null (open).
 * @param {unknown} v @param {string} name @param {boolean} lines 1-based line numbers (integers >= 1)
 * @returns {[number | null, number | null] | undefined}
 */
function range(v, name, lines) {
  if (v === undefined || v === null) return undefined;
  if (!Array.isArray(v) || v.length !== 2) return invalid(`${name} must be [first, last] (either may be null), got ${String(v)}`);
  return /** @type {[number | null, number | null]} */ (v.map((e) => {
    if (e === null) return null;
    if (lines ? !(Number.isSafeInteger(e) && e >= 1) : !(typeof e === 'number' && Number.isFinite(e)))
      invalid(`${name} must hold ${lines ? '1-based line numbers' : 'finite times'} or null, got ${String(e)}`);
    return e;
  }));
}

// Chunks cross into the wasm heap in slices of this size, so that one huge
// chunk cannot exhaust the capped heap (the parser is incremental anyway).
const SLICE_BYTES = 16 * 1024 * 1024;

/** Concatenates batches field by field. @param {any[]} bs */
function mergeBatches(bs) {
  if (bs.length === 1) return bs[0];
  const count = bs.reduce((n, b) => n + b.count, 0);
  /** @type {any} */
  const out = { count };
  for (const k of ['x', 'y', 'azimuthDeg', 't', 'reference', 'line', 'label']) {
    if (!bs[0][k]) continue;
    const a = new /** @type {any} */ (bs[0][k].constructor)(count);
    let at = 0;
    for (const b of bs) a.set(b[k], at), (at += b[k].length);
    out[k] = a;
  }
  return out;
}

/**
 * @param {any} mod Embind module
 * @param {(fn: () => any) => any} call guarded caller
 * @param {unknown} options
 */
export function createStreamParser(mod, call, options) {
  const columns = ['x', 'y', 'azimuth', 'time', 'reference'];
  const given = options && typeof options === 'object' ? /** @type {Record<string, unknown>} */ (options) : {};
  const rest = Object.fromEntries(Object.entries(given).filter(([k]) => !columns.includes(k) && k !== 'rows' && k !== 'timeRange'));
  const o = mergeOptions(options == null ? options : rest, { delimiter: '', ...mod.defaultParserOptions() }, 'options');
  for (const k of columns) o[k] = column(given[k], `options.${k}`);
  o.rows = range(given.rows, 'options.rows', true);
  o.timeRange = range(given.timeRange, 'options.timeRange', false);
  if (typeof o.format !== 'string') invalid(`options.format must be 'auto', 'csv', 'raw' or 'keyvalue'`);
  if (typeof o.delimiter !== 'string' || o.delimiter.length > 1) invalid(`options.delimiter must be one character or '' (detect)`);
  if (typeof o.checksum !== 'string') invalid(`options.checksum must be 'auto', 'required' or 'ignored'`);
  for (const k of ['maxLineLength', 'maxSamples', 'maxRejectsKept'])
    if (!Number.isSafeInteger(o[k]) || o[k] < 0) invalid(`options.${k} must be a non-negative integer, got ${o[k]}`);
  // The ranges and the delimiter rule are the core's (magcal::validate).
  check(mod.validateParserOptions(o));

  const p = call(() => new mod.Parser(o));
  /** @type {null | {rejected: any[], rejectedCount: number, lines: number, samples: number, header: string[], hasAzimuth: boolean, hasTime: boolean, counts: any, detected: any, labels: string[]}} */
  let done = null;
  const live = () => {
    if (done) invalid('this parser was finished or closed');
    return p;
  };
  const info = () => done || {
    rejected: p.rejected(), rejectedCount: p.rejectedCount(), lines: p.lines(), samples: p.samples(),
    header: p.header(), hasAzimuth: p.hasAzimuth(), hasTime: p.hasTime(), counts: p.counts(), detected: p.detected(),
    labels: p.labels(),
  };
  const release = () => {
    if (done) return;
    done = info();
    registry?.unregister(parser);
    p.delete();
  };
  const run = (/** @type {() => any} */ fn) => {
    const r = call(fn);
    if (r.status !== 0) throw new MagcalError(r.code, r.message, { samples: batchOf(r) });
    return batchOf(check(r));
  };

  const parser = {
    feed(chunk) {
      const bytes = bytesOf(chunk);
      const q = live();
      if (!(bytes instanceof Uint8Array) || bytes.length <= SLICE_BYTES) return run(() => q.feed(bytes));
      const parts = [];
      for (let i = 0; i < bytes.length; i += SLICE_BYTES) {
        const part = bytes.subarray(i, i + SLICE_BYTES);
        parts.push(run(() => q.feed(part)));
      }
      return mergeBatches(parts);
    },
    finish() {
      const q = live();
      try {
        return run(() => q.finish());
      } finally {
        release();
      }
    },
    close: release,
    [disposeSymbol]: release,
    get rejected() { return info().rejected; },
    get rejectedCount() { return info().rejectedCount; },
    get lines() { return info().lines; },
    get samples() { return info().samples; },
    get header() { return info().header; },
    get hasAzimuth() { return info().hasAzimuth; },
    get hasTime() { return info().hasTime; },
    /** What became of every line: samples + skipped + unselected + header + rejected = lines. */
    get counts() { return info().counts; },
    /** The delimiter, field count, columns and line format the parser detected. */
    get detected() { return info().detected; },
    /** Azimuth labels (text in the azimuth column) in order of first appearance; batch.label indexes them. */
    get labels() { return info().labels; },
  };
  registry?.register(parser, p, parser);
  return parser;
}

/**
 * Groups parsed batches into one set per azimuth, in order of first
 * appearance, as the core's SetGrouper does (a missing azimuth counts as 0;
 * a sample with a label (batch.label >= 0) goes to its label's set, whose
 * azimuthDeg is NaN; more than `maxSets` distinct azimuths is
 * LIMIT_EXCEEDED). Counts first, then fills typed arrays: no per-sample JS
 * arrays. The result can be passed to calibrate().
 * @param {Array<{count: number, x: Float64Array, y: Float64Array, azimuthDeg: Float64Array, line: Float64Array, label?: Int32Array}>} batches
 * @param {number} [maxSets]
 * @param {string[]} [labels] the parser's labels, to name labelled sets
 * @returns {Array<{azimuthDeg: number, label: string | null, x: Float64Array, y: Float64Array, line: Float64Array, firstLine: number, lastLine: number}>}
 */
// The default is magcal::limits::max_sets; js/test/corruption.test.mjs checks it against limits().
export function groupByAzimuth(batches, maxSets = 10000, labels = []) {
  if (!Array.isArray(batches)) batches = [batches];
  // Numbers and labels never share a key: labels are kept as strings.
  /** @type {Map<number | string, number>} */
  const index = new Map();
  /** @type {number[]} */
  const counts = [];
  /** @type {(number | string)[]} */
  const keys = [];
  // Each sample's set, found once: rows of one azimuth usually come
  // together, so the set of the sample before is tried first and the map
  // is asked only where the azimuth (or label) changes.
  const total = batches.reduce((n, b) => n + b.count, 0);
  const setOf = new Int32Array(total);
  let lastLabel = -2, lastAz = NaN, lastSet = -1, at = 0;
  for (const b of batches) {
    // Locals: a batch made by the bindings is a dictionary-mode object,
    // whose property reads in the loop cost more than the loop's work.
    const lab = b.label, azs = b.azimuthDeg, n = b.count;
    for (let i = 0; i < n; i++, at++) {
      const l = lab ? lab[i] : -1;
      const az = l >= 0 ? 0 : Number.isNaN(azs[i]) ? 0 : azs[i];
      if (l !== lastLabel || (l < 0 && az !== lastAz)) {
        const key = l >= 0 ? `#${l}` : az;
        let k = index.get(key);
        if (k === undefined) {
          if (counts.length >= maxSets)
            throw new MagcalError('LIMIT_EXCEEDED', `line ${b.line[i]}: more than ${maxSets} distinct azimuths (the cap on sets); is the azimuth column really an azimuth?`);
          index.set(key, (k = counts.length));
          counts.push(0);
          keys.push(key);
        }
        lastLabel = l, lastAz = az, lastSet = k;
      }
      setOf[at] = lastSet;
      counts[lastSet]++;
    }
  }
  const sets = keys.map((a, k) => {
    const l = typeof a === 'string' ? Number(a.slice(1)) : -1;
    return {
      azimuthDeg: l >= 0 ? NaN : /** @type {number} */ (a),
      label: l >= 0 ? (labels[l] ?? `label ${l}`) : null,
      x: new Float64Array(counts[k]), y: new Float64Array(counts[k]), line: new Float64Array(counts[k]), firstLine: 0, lastLine: 0,
    };
  });
  // Copied run by run (a run: consecutive samples of one set), three
  // TypedArray.set calls each: a capture recorded one azimuth after another
  // is a handful of runs, where a copy per sample cost about 300 ns in Node.
  const fill = new Int32Array(sets.length);
  at = 0;
  for (const b of batches) {
    const n = b.count, bx = b.x, by = b.y, bl = b.line;
    for (let i = 0; i < n; ) {
      const k = setOf[at];
      let end = i + 1;
      while (end < n && setOf[at + end - i] === k) end++;
      const s = sets[k], j = fill[k];
      s.x.set(bx.subarray(i, end), j);
      s.y.set(by.subarray(i, end), j);
      s.line.set(bl.subarray(i, end), j);
      if (j === 0) s.firstLine = bl[i];
      s.lastLine = bl[end - 1];
      fill[k] = j + end - i;
      at += end - i;
      i = end;
    }
  }
  return sets;
}

/**
 * The core's split_turns: batches of an unlabelled log into one set per
 * complete roll turn, in input order (label "turn N", azimuthDeg NaN).
 * NOT_ELLIPSE naming the rows when the log holds several rotation planes.
 * @param {any} mod @param {(fn: () => any) => any} call
 * @param {Array<{count: number, x: Float64Array, y: Float64Array, line: Float64Array}>} batches
 */
export function splitTurns(mod, call, batches) {
  if (!Array.isArray(batches)) batches = [batches];
  const all = batches.length === 1 ? batches[0] : mergeBatches(batches.map((b) => ({ count: b.count, x: b.x, y: b.y, line: b.line })));
  return check(call(() => mod.splitTurns(all.x, all.y, all.line))).sets;
}
