/**
 * Many captures, one calibration each (calibrateMany), and the batch
 * summary in the columns `magcal batch` writes (summaryRecord,
 * batchSummaryCsv). The columns, their kinds and where each value comes
 * from are the core's table (magcal/batch_summary.hpp), through the
 * description the wasm build writes: this file only formats them.
 * @module magcal/batch
 */
import description from './generated/description.js';
import { MagcalError, invalid } from './errors.js';

// The placeholder description of a clean clone (before the first wasm
// build) has no summary columns; the functions then have none to write.
// The core's table arrives as text, a line "name js kind documentField
// element" per column (js: the name in the package's camelCase;
// documentField "-": a column of the run). A document field is K, b or
// report.NAME, whose package name is the report table's.
const REPORT_JS = new Map((description.report ?? []).map((f) => [f.name, f.js]));
const jsPath = (/** @type {string} */ field) =>
  field === '-' ? '' : field.startsWith('report.') ? `report.${REPORT_JS.get(field.slice(7)) ?? field.slice(7)}` : field;
const COLUMNS = (description.summaryColumns ?? '').split('\n').filter(Boolean).map((line) => {
  const [name, js, kind, field, element] = line.split(' ');
  return { name, js, kind, jsField: jsPath(field), element: Number(element) };
});
const STATUSES = (description.summaryStatuses ?? '').split(' ');

/** The summary's column names, in order (the CSV header, the JSONL keys). */
export const SUMMARY_COLUMNS = Object.freeze(COLUMNS.map((c) => c.name));

/** The library version the summary records (magcal_version() of the native CLI). */
export const LIBRARY_VERSION = description.libraryVersion ?? '';

/**
 * The shortest text that reads back as the same double, in the form C++'s
 * std::to_chars writes it, as the core's magcal::number_text does for the
 * native CLI's summaries (core/include/magcal/number_text.hpp; the digits
 * here are JS's own shortest ones, so only the layout is restated): the fixed or the
 * scientific form, whichever is shorter, fixed on a tie, an exponent of at
 * least two digits ("1e-07"), a whole number in its exact digits; '' for
 * NaN and infinities.
 * @param {number} v
 */
export function numberText(v) {
  if (!Number.isFinite(v)) return '';
  if (v === 0) return Object.is(v, -0) ? '-0' : '0';
  const [mantissa, exp] = v.toExponential().split('e');
  const e = Number(exp);
  const sign = mantissa.startsWith('-') ? '-' : '';
  const digits = mantissa.replace('-', '').replace('.', '');
  const scientific = `${sign}${digits[0]}${digits.length > 1 ? `.${digits.slice(1)}` : ''}e${e < 0 ? '-' : '+'}${String(Math.abs(e)).padStart(2, '0')}`;
  let fixed;
  if (e < 0) fixed = `${sign}0.${'0'.repeat(-e - 1)}${digits}`;
  // A whole number past its shortest digits: std::to_chars writes its exact
  // digits (123456789012345683968, not ...680000).
  else if (e + 1 >= digits.length) fixed = `${sign}${BigInt(Math.abs(v))}`;
  else fixed = `${sign}${digits.slice(0, e + 1)}.${digits.slice(e + 1)}`;
  return scientific.length < fixed.length ? scientific : fixed;
}

/** A CSV field, quoted where it holds a comma, a quote or a line break (RFC 4180). */
function csvField(/** @type {string} */ s) {
  return /[",\r\n]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s;
}

/** The value at a dotted path of the package's names ("report.quality.grade"). */
function at(/** @type {any} */ obj, /** @type {string} */ path) {
  return path.split('.').reduce((o, k) => (o == null ? undefined : o[k]), obj);
}

/**
 * One unit's summary record, keyed by the columns' package names (unit,
 * inputSha256, predictedRollRmsDeg, k11, bX, ...), from a calibrateMany()
 * result; `extra` gives what the calibration does not know: the file, the
 * input's SHA-256, the canonical options, the time (default now), the
 * library version (default this package's core).
 * @param {{unit: string, status: string, message: string, calibration: any}} result
 * @param {{file?: string, inputSha256?: string, options?: string, createdUtc?: string, libraryVersion?: string}} [extra]
 */
export function summaryRecord(result, extra = {}) {
  if (result == null || typeof result !== 'object') invalid('result must be a calibrateMany() result');
  const cal = result.calibration ?? null;
  const azimuths = cal?.report?.azimuths ?? [];
  const used = azimuths.reduce((n, a) => n + a.used, 0);
  const left = azimuths.reduce((n, a) => n + a.samples - a.used, 0);
  /** @type {Record<string, any>} */
  const run = {
    unit: result.unit,
    file: extra.file ?? '',
    inputSha256: extra.inputSha256 ?? '',
    samplesUsed: used,
    // As the CLI counts them: rejected input lines plus the samples the fits left out.
    samplesRejected: (cal?.report?.input?.rejected ?? 0) + left,
    status: result.status,
    message: result.message ?? '',
    libraryVersion: extra.libraryVersion ?? LIBRARY_VERSION,
    options: extra.options ?? '',
    createdUtc: extra.createdUtc ?? new Date().toISOString().replace(/\.\d+Z$/, 'Z'),
  };
  /** @type {Record<string, any>} */
  const record = {};
  for (const c of COLUMNS) {
    if (!c.jsField) record[c.js] = run[c.js];
    else if (!cal) record[c.js] = null;
    else {
      const v = at(cal, c.jsField);
      record[c.js] = c.kind === 'number' ? (Array.isArray(v) ? v.flat()[c.element] : v) : v;
    }
  }
  return record;
}

/**
 * The fields of one record as the CLI's CSV row writes them: numbers in
 * their shortest form, '' for a value that is absent (a failed unit's
 * numbers) or not finite.
 * @param {Record<string, any>} record
 * @returns {string[]}
 */
export function summaryFields(record) {
  if (record == null || typeof record !== 'object') invalid('record must be a summaryRecord() result');
  return COLUMNS.map((c) => {
    const v = record[c.js];
    if (v == null) return '';
    if (c.kind === 'number') return numberText(v);
    if (c.kind === 'count') return String(v);
    return String(v);
  });
}

/**
 * The summary CSV: the header, then one row per record, each line ending in
 * "\n" (the bytes of the native CLI's --summary for the same records).
 * @param {Iterable<Record<string, any>>} records
 */
export function batchSummaryCsv(records) {
  const lines = [SUMMARY_COLUMNS.join(',')];
  for (const r of records) lines.push(summaryFields(r).map(csvField).join(','));
  return `${lines.join('\n')}\n`;
}

/**
 * Calibrates the units in one call of the core's calibrate_many (`runMany`,
 * the instance's one wasm binding): `prepare` turns a unit's sets, options
 * and input into the binding's arguments as calibrate() does (its checks
 * included), `runMany` takes them all and gives one status object per unit,
 * in order. A unit that fails is its own result (status 'failed', the
 * error's code and message), not the call's; a grade worse than
 * options.minGrade is 'low_grade', as in `magcal batch --min-grade`.
 * @param {(sets: any, options: any, input: any) => any} prepare
 * @param {(args: any[]) => any[]} runMany
 * @param {Array<{unit: string, sets: any, options?: object, input?: any}>} units
 * @param {object & {minGrade?: string}} [options] shared by every unit; a unit's own options override them
 */
export function calibrateManyWith(prepare, runMany, units, options = {}) {
  if (!Array.isArray(units)) invalid('units must be an array of {unit, sets}');
  const { minGrade = 'F', ...common } = options ?? {};
  if (typeof minGrade !== 'string' || !/^[A-F]$/.test(minGrade)) invalid(`options.minGrade must be a grade A (best) to F, got ${JSON.stringify(minGrade)}`);
  units.forEach((u, i) => {
    if (u == null || typeof u !== 'object' || typeof u.unit !== 'string' || u.unit === '') invalid(`units[${i}].unit must be a non-empty string`);
  });
  const failed = (/** @type {any} */ u, /** @type {string} */ code, /** @type {string} */ message) =>
    ({ unit: u.unit, status: STATUSES[3] ?? 'failed', code, message, calibration: null });
  /** @type {any[]} */
  const results = new Array(units.length);
  /** @type {any[]} */
  const args = [];
  /** @type {number[]} */
  const index = [];
  units.forEach((u, i) => {
    try {
      args.push(prepare(u.sets, { ...common, ...(u.options ?? {}) }, u.input ?? null));
      index.push(i);
    } catch (e) {
      if (!(e instanceof MagcalError) || e.code === 'INTERNAL' || e.code === 'OUT_OF_MEMORY') throw e;
      results[i] = failed(u, e.code, e.message);
    }
  });
  const done = args.length > 0 ? runMany(args) : [];
  done.forEach((r, k) => {
    const u = units[index[k]];
    if (r.status !== 0) {
      const code = r.code || 'INTERNAL';
      // The instance's own failures stay the call's, as calibrate()'s would.
      if (code === 'INTERNAL' || code === 'OUT_OF_MEMORY') throw new MagcalError(code, r.message);
      results[index[k]] = failed(u, code, r.message);
      return;
    }
    const calibration = r.calibration;
    const grade = calibration.report.quality.grade;
    const low = grade > minGrade;
    results[index[k]] = {
      unit: u.unit,
      status: low ? STATUSES[2] ?? 'low_grade' : STATUSES[0] ?? 'ok',
      code: null,
      message: low ? `grade ${grade} is below minGrade ${minGrade}` : '',
      calibration,
    };
  });
  return results;
}
