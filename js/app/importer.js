// CSV import: a preview of the first rows with the columns the parser
// would use (or, for a file without a header, the columns the user
// confirms), then the whole file parsed with a fresh parser in a worker.
import { parseFile } from './parse-file.js';
import { thrown, messageOf } from './text.js';

/** @typedef {import('../index.d.ts').Magcal} Magcal */
/** @typedef {import('../index.d.ts').StreamParserOptions} StreamParserOptions */
/** @typedef {import('./parse-file.js').ParsedFile} ParsedFile */
/** Columns by 0-based index; -1: none. @typedef {{x: number, y: number, azimuth: number, time: number}} Mapping */
/**
 * The preview's samples (a ParsedBatch, or two of them joined: then without labels).
 * @typedef {{count: number, x: Float64Array, y: Float64Array, azimuthDeg: Float64Array, t: Float64Array, line: Float64Array, label?: Int32Array}} PreviewBatch
 */
/**
 * What the preview's parser said about the file.
 * @typedef {{header: string[], hasAzimuth: boolean, hasTime: boolean, rejected: import('../index.d.ts').RejectedLine[], rejectedCount: number,
 *   lines: number, detected: import('../index.d.ts').DetectedLayout | null, labels: string[]}} PreviewInfo
 */
/**
 * A whole-file parse stopped by cancel() before the worker answered.
 * @typedef {{cancelled: true, samples: 0, columns: null, rejected: never[], rejectedCount: 0, lines: 0, header: never[], capMessage: '',
 *   linesNotRead: 0, error: ''}} CancelledParse
 */

// Enough for the first two thousand lines; parsed on the main thread (~15 ms).
const PREVIEW_BYTES = 32 * 1024;
const PREVIEW_ROWS = 8;

/** The core parser's delimiter rule for a line (tab, then ';', then ',', else spaces). */
export const delimiterOf = (/** @type {string} */ line) => (line.includes('\t') ? '\t' : line.includes(';') ? ';' : line.includes(',') ? ',' : ' ');
/** @type {Record<string, string>} */
const DELIM_NAMES = { '\t': 'tab', ';': 'semicolon', ',': 'comma', ' ': 'spaces' };

/** Splits a line as the parser does (whitespace runs for ' ', quotes stripped). @param {string} line @param {string} delim */
export function fieldsOf(line, delim) {
  const raw = delim === ' ' ? line.trim().split(/\s+/) : line.split(delim);
  return raw.map((f) => f.trim().replace(/^"(.*)"$/, '$1'));
}

const num = (/** @type {string} */ s) => (s !== '' && Number.isFinite(Number(s)) ? Number(s) : NaN);

/**
 * A guess at the columns of a file without a header, from the values: a
 * column that only ever counts up is a sequence or a time; one with a few
 * repeated values between -360 and 360 may be an azimuth; x and y are the
 * last two of the others. Only ever shown for the user to confirm.
 * @param {string[][]} rows numeric fields of data lines
 * @param {number} ncols
 * @returns {Mapping}
 */
export function guessColumns(rows, ncols) {
  const cols = Array.from({ length: ncols }, (_, j) => rows.map((r) => num(r[j])));
  const increasing = cols.map((c) => c.length > 2 && c.every((v, i) => i === 0 || v > c[i - 1]));
  const integerStep = cols.map((c, j) => increasing[j] && c.every((v, i) => i === 0 || v - c[i - 1] === 1));
  const azimuthLike = cols.map((c, j) => {
    if (increasing[j] || c.length < 20 || c.some((v) => !Number.isFinite(v) || v < -360 || v > 360)) return false;
    const distinct = new Set(c).size;
    return distinct <= Math.max(2, c.length / 50);
  });
  const others = cols.map((_, j) => j).filter((j) => !increasing[j] && !azimuthLike[j]);
  const time = increasing.findIndex((inc, j) => inc && !integerStep[j]);
  const m = {
    x: others.length >= 2 ? others[others.length - 2] : Math.max(0, ncols - 2),
    y: others.length >= 2 ? others[others.length - 1] : ncols - 1,
    azimuth: azimuthLike.indexOf(true),
    time: time >= 0 ? time : increasing.findIndex(Boolean),
  };
  if (m.time === m.x || m.time === m.y) m.time = -1;
  return m;
}

/**
 * Parser options for an explicit mapping (indices; -1 = none). With the
 * field names the parser reported (a header, Raw: or key-value lines) the
 * columns are passed by name: an index into a key-value line's names is not
 * a field index of the line.
 * @param {Mapping} mapping
 * @param {string | undefined} delimiter
 * @param {string[]} [names]
 * @returns {StreamParserOptions}
 */
export function parserOptionsOf(mapping, delimiter, names = []) {
  const ref = (/** @type {number} */ j) => (names.length > 0 && names[j] !== undefined ? names[j] : j);
  /** @type {StreamParserOptions} */
  const o = { x: ref(mapping.x), y: ref(mapping.y) };
  if (delimiter) o.delimiter = delimiter;
  if (mapping.azimuth >= 0) o.azimuth = ref(mapping.azimuth);
  if (mapping.time >= 0) o.time = ref(mapping.time);
  return o;
}

/**
 * The column index whose values match `values` on the given raw rows.
 * @param {number[]} values @param {number[]} lineNos @param {Map<number, string>} rawByLine @param {string} delim
 */
function columnOf(values, lineNos, rawByLine, delim) {
  const n = Math.min(values.length, 50);
  if (!n) return -1;
  const first = rawByLine.get(lineNos[0]);
  if (!first) return -1;
  const width = fieldsOf(first, delim).length;
  for (let j = 0; j < width; j++) {
    let ok = true;
    for (let k = 0; k < n && ok; k++) {
      const raw = rawByLine.get(lineNos[k]);
      if (raw === undefined) continue;
      const v = num(fieldsOf(raw, delim)[j]);
      ok = Object.is(v, values[k]) || v === values[k];
    }
    if (ok) return j;
  }
  return -1;
}

/**
 * Parses the first part of a file with a fresh parser.
 * @param {Magcal} magcal
 * @param {File} file
 * @param {{parser: StreamParserOptions, mapping?: Mapping, names?: string[]}} how
 *   parser: the form's options (names or indices); mapping: explicit columns (wins); names: the fields the parser named
 */
export async function previewFile(magcal, file, how) {
  // The parser gets the bytes (as the whole import will); the table the text.
  let bytes = new Uint8Array(await file.slice(0, PREVIEW_BYTES).arrayBuffer());
  const whole = file.size <= PREVIEW_BYTES;
  if (!whole && bytes.lastIndexOf(10) > 0) bytes = bytes.subarray(0, bytes.lastIndexOf(10) + 1);
  const text = new TextDecoder().decode(bytes);
  const lines = text.split('\n').map((l) => l.replace(/\r$/, ''));
  if (!whole || lines.at(-1) === '') lines.pop();
  const rawByLine = new Map(lines.map((l, i) => [i + 1, l]));
  const firstReal = lines.find((l) => l.trim() && !l.trim().startsWith('#')) ?? '';
  const delim = how.parser.delimiter || delimiterOf(firstReal);
  const dataLines = lines.filter((l) => l.trim() && !l.trim().startsWith('#'));
  const firstFields = fieldsOf(firstReal, delim);
  const headerLike = firstFields.some((f) => Number.isNaN(num(f)));
  const dataRows = dataLines.slice(headerLike ? 1 : 0, headerLike ? 401 : 400).map((l) => fieldsOf(l, delim));
  const ncols = Math.max(firstFields.length, ...dataRows.slice(0, 20).map((r) => r.length));

  const options = how.mapping ? parserOptionsOf(how.mapping, how.parser.delimiter, how.names) : { ...how.parser };
  /** @type {PreviewBatch | null} */
  let batch = null;
  /** @type {PreviewInfo} */
  let info;
  let error = '';
  try {
    const p = magcal.createStreamParser(options);
    try {
      const first = p.feed(bytes);
      batch = first;
      const last = whole ? p.finish() : null;
      if (last && last.count) {
        const join = (/** @type {'x' | 'y' | 'azimuthDeg' | 't' | 'line'} */ k) => {
          const a = new Float64Array(first.count + last.count);
          a.set(first[k]);
          a.set(last[k], first.count);
          return a;
        };
        batch = { count: first.count + last.count, x: join('x'), y: join('y'), azimuthDeg: join('azimuthDeg'), t: join('t'), line: join('line') };
      }
    } catch (e) {
      const samples = thrown(e).details?.samples;
      if (samples) batch = samples;
      else error = messageOf(e);
    }
    info = { header: p.header, hasAzimuth: p.hasAzimuth, hasTime: p.hasTime, rejected: p.rejected, rejectedCount: p.rejectedCount, lines: p.lines, detected: p.detected, labels: p.labels };
    p.close();
  } catch (e) {
    error = messageOf(e);
    info = { header: [], hasAzimuth: false, hasTime: false, rejected: [], rejectedCount: 0, lines: 0, detected: null, labels: [] };
  }
  batch ??= { count: 0, x: new Float64Array(0), y: new Float64Array(0), azimuthDeg: new Float64Array(0), t: new Float64Array(0), line: new Float64Array(0) };

  // Which columns the parser actually read: its own answer when the lines
  // name their fields (a header, MotionCal's Raw: lines, key-value pairs),
  // else found from the values it returned.
  let mapping = how.mapping;
  const d = info.detected;
  const named = info.header.length > 0 && d;
  if (!mapping && named) mapping = { x: d.x, y: d.y, azimuth: d.azimuth, time: d.time };
  if (!mapping) {
    const lineNos = Array.from(batch.line.subarray(0, 50));
    const find = (/** @type {Float64Array} */ arr) => columnOf(Array.from(arr.subarray(0, 50)), lineNos, rawByLine, delim);
    mapping = batch.count
      ? { x: find(batch.x), y: find(batch.y), azimuth: info.hasAzimuth ? find(batch.azimuthDeg) : -1, time: info.hasTime ? find(batch.t) : -1 }
      : { x: -1, y: -1, azimuth: -1, time: -1 };
  }
  const hasHeader = info.header.length > 0;
  // Raw: and key-value lines do not split into their named fields by the
  // delimiter: the table shows what the parser read from each line instead.
  const format = d?.format ?? 'csv';
  return {
    format, labels: info.labels ?? [],
    file, whole, previewBytes: bytes.length, delim, delimName: DELIM_NAMES[delim] ?? JSON.stringify(delim), ncols, hasHeader,
    header: info.header, names: format === 'csv' ? Array.from({ length: ncols }, (_, j) => (hasHeader && info.header[j]) || `column ${j}`) : [...info.header],
    mapping, explicit: !!how.mapping, batch, info, error, lines, dataRows,
    rows: lines.slice(0, PREVIEW_ROWS + 4).map((l, i) => ({ line: i + 1, fields: fieldsOf(l, delim), text: l })).filter((r) => r.text.trim()).slice(0, PREVIEW_ROWS),
    // Without a header and with 3 or more columns the parser's default
    // (azimuth, x, y) is a guess: the user must confirm the columns.
    needsConfirm: !hasHeader && ncols >= 3 && how.parser.x === undefined && how.parser.y === undefined,
  };
}

/**
 * Parses the whole file in a module worker (or here, if workers fail);
 * returns {promise, cancel}.
 * @param {Magcal} magcal
 * @param {File} file
 * @param {{parser: StreamParserOptions, maxSamples: number}} opts
 * @param {(done: number, total: number, samples: number) => void} [onProgress]
 * @returns {{promise: Promise<ParsedFile | CancelledParse>, cancel: () => void}}
 */
export function parseWholeFile(magcal, file, opts, onProgress) {
  /** @type {Worker | null} */
  let worker = null;
  try {
    worker = new Worker(new URL('./import-worker.js', import.meta.url), { type: 'module' });
  } catch {
    worker = null;
  }
  if (!worker) {
    let stop = false;
    return {
      promise: parseFile(magcal, file, opts, { cancelled: () => stop, progress: onProgress, yieldEvery: () => new Promise((r) => setTimeout(r, 0)) }),
      cancel: () => (stop = true),
    };
  }
  /** @type {((r: CancelledParse) => void) | undefined} */
  let settle;
  /** @type {Promise<ParsedFile | CancelledParse>} */
  const promise = new Promise((resolve, reject) => {
    settle = resolve;
    worker.onmessage = (e) => {
      /** @type {{type: 'progress', done: number, total: number, samples: number} | {type: 'done', result?: ParsedFile, error?: string}} */
      const m = e.data;
      if (m.type === 'progress') onProgress?.(m.done, m.total, m.samples);
      else if (m.type === 'done') {
        worker.terminate();
        if (m.result) resolve(m.result);
        else reject(new Error(m.error));
      }
    };
    worker.onerror = (e) => {
      worker.terminate();
      reject(new Error(`import worker failed: ${e.message ?? e}`));
    };
  });
  worker.postMessage({ type: 'parse', file, parser: opts.parser, maxSamples: opts.maxSamples });
  return {
    promise,
    cancel: () => {
      worker.postMessage({ type: 'cancel' });
      // A worker stuck in a long chunk is stopped outright after a moment.
      setTimeout(() => {
        worker.terminate();
        settle?.({ cancelled: true, samples: 0, columns: null, rejected: [], rejectedCount: 0, lines: 0, header: [], capMessage: '', linesNotRead: 0, error: '' });
      }, 500);
    },
  };
}
