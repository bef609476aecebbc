// Parses a whole recorded file with a fresh parser of its own (its own
// header, delimiter and columns: nothing carries over from an earlier
// import or from the serial port). Runs in the import worker, or on the
// main thread when workers are not available; the same code either way.

import { thrown, messageOf } from './text.js';

/** @typedef {import('../index.d.ts').ParsedBatch} ParsedBatch */
/** @typedef {'x' | 'y' | 'azimuthDeg' | 't' | 'line' | 'label'} ColumnName */
/** @typedef {Record<ColumnName, Float64Array>} ColumnData */

const CHUNK = 1 << 20; // bytes read and parsed per step (a few ms of work)
/** @type {ColumnName[]} */
const COLUMNS = ['x', 'y', 'azimuthDeg', 't', 'line', 'label'];

/** Growable Float64Array columns. */
class Columns {
  constructor() {
    this.n = 0;
    this.cap = 0;
    /** @type {ColumnData} */
    this.data = { x: new Float64Array(0), y: new Float64Array(0), azimuthDeg: new Float64Array(0), t: new Float64Array(0), line: new Float64Array(0), label: new Float64Array(0) };
  }
  /** @param {ParsedBatch} batch @param {number} [count] */
  add(batch, count = batch.count) {
    if (this.n + count > this.cap) {
      this.cap = Math.max(this.n + count, this.cap * 2, 4096);
      for (const k of COLUMNS) {
        const a = new Float64Array(this.cap);
        a.set(this.data[k].subarray(0, this.n));
        this.data[k] = a;
      }
    }
    // A batch without labels (numbers in the azimuth column) is label -1.
    for (const k of COLUMNS) {
      const from = batch[k];
      if (from) this.data[k].set(from.subarray(0, count), this.n); else this.data[k].fill(-1, this.n, this.n + count);
    }
    this.n += count;
  }
  /** @returns {ColumnData} */
  trimmed() {
    return /** @type {ColumnData} */ (Object.fromEntries(COLUMNS.map((k) => [k, this.data[k].slice(0, this.n)])));
  }
}

/** @param {Uint8Array} bytes */
const countNewlines = (bytes) => {
  let n = 0;
  for (let i = 0; i < bytes.length; i++) if (bytes[i] === 10) n++;
  return n;
};

/**
 * @typedef {{cancelled: boolean, samples: number, columns: ColumnData, rejected: import('../index.d.ts').RejectedLine[], rejectedCount: number,
 *   lines: number, header: string[], hasAzimuth: boolean, hasTime: boolean, labels: string[], capMessage: string, linesNotRead: number,
 *   error: string}} ParsedFile
 */

/**
 * @param {import('../index.d.ts').Magcal} magcal createMagcal()'s API
 * @param {Blob} file
 * @param {{parser: import('../index.d.ts').StreamParserOptions, maxSamples: number}} opts parser options (explicit columns) and the sample budget
 * @param {{progress?: (done: number, total: number, samples: number) => void, cancelled?: () => boolean, yieldEvery?: () => Promise<void>}} hooks
 * @returns {Promise<ParsedFile>}
 */
export async function parseFile(magcal, file, opts, hooks = {}) {
  const parser = magcal.createStreamParser({ ...opts.parser, maxSamples: Math.max(0, opts.maxSamples) });
  const cols = new Columns();
  let capMessage = '';
  let linesNotRead = 0;
  let newlines = 0;
  let lastByte = 10;
  let error = '';
  let cancelled = false;
  /** @type {Pick<ParsedFile, 'rejected' | 'rejectedCount' | 'lines' | 'header' | 'hasAzimuth' | 'hasTime' | 'labels'>} (set in finally) */
  let info;
  try {
    for (let at = 0; at < file.size; at += CHUNK) {
      if (hooks.cancelled?.()) {
        cancelled = true;
        break;
      }
      const bytes = new Uint8Array(await file.slice(at, at + CHUNK).arrayBuffer());
      newlines += countNewlines(bytes);
      lastByte = bytes.length ? bytes[bytes.length - 1] : lastByte;
      if (!capMessage) {
        try {
          cols.add(parser.feed(bytes));
        } catch (e) {
          const t = thrown(e);
          if (t.code !== 'LIMIT_EXCEEDED') throw e;
          // The parser's own message ("line N: more than M samples ..."); the
          // rest of the file is only counted, so the report can say how much.
          capMessage = String(t.message);
          if (t.details?.samples) cols.add(t.details.samples);
        }
      }
      hooks.progress?.(Math.min(file.size, at + CHUNK), file.size, cols.n);
      await hooks.yieldEvery?.();
    }
    if (!cancelled && !capMessage) {
      try {
        cols.add(parser.finish());
      } catch (e) {
        const t = thrown(e);
        if (t.code !== 'LIMIT_EXCEEDED') throw e;
        capMessage = String(t.message);
        if (t.details?.samples) cols.add(t.details.samples);
      }
    }
    if (capMessage && !cancelled) {
      const total = newlines + (lastByte !== 10 && file.size > 0 ? 1 : 0);
      linesNotRead = Math.max(0, total - (cols.n ? cols.data.line[cols.n - 1] : 0));
    }
  } catch (e) {
    error = messageOf(e);
  } finally {
    info = {
      rejected: parser.rejected, rejectedCount: parser.rejectedCount, lines: parser.lines,
      header: parser.header, hasAzimuth: parser.hasAzimuth, hasTime: parser.hasTime, labels: parser.labels,
    };
    parser.close();
  }
  return { cancelled, samples: cols.n, columns: cols.trimmed(), capMessage, linesNotRead, error, ...info };
}
