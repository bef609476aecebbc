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
const batchOf = (r) => ({ count: r.count, x: r.x, y: r.y, azimuthDeg: r.azimuthDeg, t: r.t, line: r.line });

// Chunks cross into the wasm heap in slices of this size, so that one huge
// chunk cannot exhaust the capped heap (the parser is incremental anyway).
const SLICE_BYTES = 16 * 1024 * 1024;

/** Concatenates batches field by field. @param {any[]} bs */
function mergeBatches(bs) {
  if (bs.length === 1) return bs[0];
  const count = bs.reduce((n, b) => n + b.count, 0);
  /** @type {any} */
  const out = { count };
  for (const k of ['x', 'y', 'azimuthDeg', 't', 'line']) {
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
  const columns = ['x', 'y', 'azimuth', 'time'];
  const given = options && typeof options === 'object' ? /** @type {Record<string, unknown>} */ (options) : {};
  const rest = Object.fromEntries(Object.entries(given).filter(([k]) => !columns.includes(k)));
  const o = mergeOptions(options == null ? options : rest, { delimiter: '', ...mod.defaultParserOptions() }, 'options');
  for (const k of columns) o[k] = column(given[k], `options.${k}`);
  if (typeof o.delimiter !== 'string' || o.delimiter.length > 1) invalid(`options.delimiter must be one character or '' (detect)`);
  for (const k of ['maxLineLength', 'maxSamples', 'maxRejectsKept'])
    if (!Number.isSafeInteger(o[k]) || o[k] < 0) invalid(`options.${k} must be a non-negative integer, got ${o[k]}`);
  if (o.maxLineLength < 16 || o.maxLineLength > 1 << 24) invalid(`options.maxLineLength must be in [16, ${1 << 24}], got ${o.maxLineLength}`);

  const p = call(() => new mod.Parser(o));
  /** @type {null | {rejected: any[], rejectedCount: number, lines: number, samples: number, header: string[], hasAzimuth: boolean, hasTime: boolean}} */
  let done = null;
  const live = () => {
    if (done) invalid('this parser was finished or closed');
    return p;
  };
  const info = () => done || {
    rejected: p.rejected(), rejectedCount: p.rejectedCount(), lines: p.lines(), samples: p.samples(),
    header: p.header(), hasAzimuth: p.hasAzimuth(), hasTime: p.hasTime(),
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
  };
  registry?.register(parser, p, parser);
  return parser;
}

/**
 * Groups parsed batches into one set per azimuth, in order of first
 * appearance, as the core's group_by_azimuth does (a missing azimuth counts
 * as 0). The result can be passed to calibrate().
 * @param {Array<{count: number, x: Float64Array, y: Float64Array, azimuthDeg: Float64Array, line: Float64Array}>} batches
 * @returns {Array<{azimuthDeg: number, x: Float64Array, y: Float64Array, line: Float64Array}>}
 */
export function groupByAzimuth(batches) {
  if (!Array.isArray(batches)) batches = [batches];
  /** @type {Map<number, {azimuthDeg: number, x: number[], y: number[], line: number[]}>} */
  const sets = new Map();
  for (const b of batches) {
    for (let i = 0; i < b.count; i++) {
      const a = Number.isNaN(b.azimuthDeg[i]) ? 0 : b.azimuthDeg[i];
      let s = sets.get(a);
      if (!s) sets.set(a, (s = { azimuthDeg: a, x: [], y: [], line: [] }));
      s.x.push(b.x[i]);
      s.y.push(b.y[i]);
      s.line.push(b.line[i]);
    }
  }
  return [...sets.values()].map((s) => ({
    azimuthDeg: s.azimuthDeg, x: Float64Array.from(s.x), y: Float64Array.from(s.y), line: Float64Array.from(s.line),
  }));
}
