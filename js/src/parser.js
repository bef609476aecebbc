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
 * Batches into sets by the core's rules (no grouping of its own here): by
 * azimuth, the core's SetGrouper (one set per distinct azimuth, a missing
 * azimuth counting as 0, or per label for batch.label >= 0, azimuthDeg NaN,
 * named from `labels`; in order of first appearance; more than
 * limits().maxSets distinct azimuths is LIMIT_EXCEEDED naming the line); by
 * turns, the core's split_turns (one set per complete roll turn, label
 * "turn N", NOT_ELLIPSE naming the rows when the log holds several rotation
 * planes).
 * @param {any} mod the main module (by turns) or the module loaded on demand (by azimuth)
 * @param {(fn: () => any) => any} call
 * @param {Array<{count: number, x: Float64Array, y: Float64Array, azimuthDeg?: Float64Array, line: Float64Array, label?: Int32Array}>} batches
 * @param {boolean} byTurns
 * @param {string[]} [labels] the parser's labels, to name labelled sets
 */
export function groupSets(mod, call, batches, byTurns, labels = []) {
  if (!Array.isArray(batches)) batches = [batches];
  // A batch's columns may be longer than its count: only the count is read.
  const head = (/** @type {any} */ a, /** @type {number} */ n) => (a && a.length > n ? a.subarray(0, n) : a);
  // A batch without labels among labelled ones: its samples are numeric (-1).
  const labelled = batches.some((b) => b.label);
  const all = mergeBatches(batches.map((b) => ({
    count: b.count, x: head(b.x, b.count), y: head(b.y, b.count), azimuthDeg: head(b.azimuthDeg, b.count),
    line: head(b.line, b.count), label: labelled ? (head(b.label, b.count) ?? new Int32Array(b.count).fill(-1)) : undefined,
  })));
  const cols = { x: all.x ?? [], y: all.y ?? [], azimuthDeg: all.azimuthDeg ?? [], line: all.line ?? [], label: all.label ?? [] };
  if (!Array.isArray(labels)) invalid('labels must be an array of strings (the parser\'s labels)');
  return check(call(() => (byTurns ? mod.splitTurns(cols) : mod.groupByAzimuth(cols, labels.map(String))))).sets;
}
