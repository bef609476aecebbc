/**
 * The native CLI's strict argument rules (cli/args.cpp), so both CLIs accept
 * and refuse the same command lines with the same messages.
 * @module magcal/cli/args
 */
import description from '../generated/description.js';

export class UsageError extends Error {}

/**
 * @param {string[]} argv arguments after the command
 * @param {Record<string, boolean>} spec option name -> takes a value
 * @returns {{positional: string[], values: Map<string, string>, flags: Set<string>, help: boolean}}
 */
export function parseArgs(argv, spec) {
  const out = { positional: [], values: new Map(), flags: new Set(), help: false };
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i];
    if (arg === '--') {  // the rest are operands, even when they start with '-'
      out.positional.push(...argv.slice(i + 1));
      break;
    }
    if (arg === '--help' || arg === '-h') {
      out.help = true;
      continue;
    }
    if (arg.length < 3 || !arg.startsWith('--')) {
      if (arg.length > 1 && arg[0] === '-' && !/[0-9.]/.test(arg[1]))
        throw new UsageError(`unknown option ${arg} (options are spelled --name)`);
      out.positional.push(arg);
      continue;
    }
    let name = arg.slice(2);
    let value;
    const eq = name.indexOf('=');
    if (eq >= 0) {
      value = name.slice(eq + 1);
      name = name.slice(0, eq);
    }
    if (!Object.hasOwn(spec, name)) throw new UsageError(`unknown option --${name}`);
    if (!spec[name]) {
      if (value !== undefined) throw new UsageError(`option --${name} takes no value`);
      out.flags.add(name);
      continue;
    }
    if (value === undefined) {
      if (i + 1 >= argv.length) throw new UsageError(`option --${name} needs a value`);
      value = argv[++i];
    }
    out.values.set(name, value);
  }
  return out;
}

const NUMBER = /^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/;

/** @param {string} option @param {string} text */
export function toDouble(option, text) {
  const v = Number(text);
  if (!NUMBER.test(text) || !Number.isFinite(v)) throw new UsageError(`option --${option}: '${text}' is not a finite number`);
  return v;
}

/** @param {string} option @param {string} text @param {number} lo @param {number} hi */
export function toInt(option, text, lo, hi) {
  if (!/^[+-]?\d+$/.test(text)) throw new UsageError(`option --${option}: '${text}' is not an integer`);
  const v = Number(text);
  if (v < lo || v > hi) throw new UsageError(`option --${option}: ${text} is out of range [${lo}, ${hi}]`);
  return v;
}

/** @param {string} option @param {string} text */
export function toU64(option, text) {
  if (!/^\d+$/.test(text) || BigInt(text) >= 1n << 64n)
    throw new UsageError(`option --${option}: '${text}' is not a non-negative integer`);
  return BigInt(text);
}

/** @param {string} option @param {string} text @param {number} min @param {number} max */
export function toDoubles(option, text, min, max) {
  const items = text.split(',');
  if (items.length > max) throw new UsageError(`option --${option}: more than ${max} values`);
  const v = items.map((s) => toDouble(option, s));
  if (v.length < min) throw new UsageError(`option --${option}: needs ${min} comma-separated values`);
  return v;
}

/** Digits = 0-based index, anything else = header name. @param {string} text */
export const toColumn = (text) => (/^\d{1,8}$/.test(text) ? Number(text) : text);

/** @param {string} text */
export function toDelimiter(text) {
  const named = { tab: '\t', '\\t': '\t', space: ' ', comma: ',', semicolon: ';' };
  if (Object.hasOwn(named, text)) return named[/** @type {keyof typeof named} */ (text)];
  // The core's delimiter rule (magcal::valid_delimiter), as the native CLI checks it.
  if (text.length === 1 && description.delimiters.includes(text)) return text;
  throw new UsageError(`option --delimiter: '${text}' is not a single separator character (or tab, space, comma, semicolon)`);
}

/**
 * "FIRST:LAST" with either side empty (open), as cli/args.cpp's to_range:
 * rows are 1-based line numbers up to 2^31 - 1, times finite numbers.
 * @param {string} option @param {string} text @param {boolean} rows
 * @returns {[number | null, number | null]}
 */
export function toRange(option, text, rows) {
  const parts = text.split(':');
  if (parts.length !== 2) throw new UsageError(`option --${option}: '${text}' is not ${rows ? 'FIRST:LAST' : 'T0:T1'} (either may be empty)`);
  const v = parts.map((s) => {
    if (s === '') return null;
    if (rows) {
      // strtoll's range: beyond it the native CLI says "not an integer" too.
      if (/^[+-]?\d+$/.test(s) && (BigInt(s) > 9223372036854775807n || BigInt(s) < -9223372036854775808n))
        throw new UsageError(`option --${option}: '${s}' is not an integer`);
      return toInt(option, s, 1, 2147483647);
    }
    return toDouble(option, s);
  });
  if (v[0] !== null && v[1] !== null && v[0] > v[1]) throw new UsageError(`option --${option}: ${parts[0]} is after ${parts[1]}`);
  return /** @type {[number | null, number | null]} */ (v);
}

/** Column and delimiter options shared by calibrate and apply. @param {ReturnType<typeof parseArgs>} a */
export function parserOptions(a) {
  /** @type {Record<string, any>} */
  const o = {};
  for (const k of ['x', 'y', 'azimuth'])
    if (a.values.has(k)) {
      const v = /** @type {string} */ (a.values.get(k));
      // "-1" is a mistyped index, not a column name (names start with a letter).
      if (/^[-+]/.test(v)) throw new UsageError(`option --${k}: '${v}' is neither a 0-based column index nor a column name`);
      o[k] = toColumn(v);
    }
  if (a.values.has('delimiter')) o.delimiter = toDelimiter(/** @type {string} */ (a.values.get('delimiter')));
  if (a.values.has('format')) {
    const f = /** @type {string} */ (a.values.get('format'));
    if (!['auto', 'csv', 'raw', 'keyvalue'].includes(f)) throw new UsageError(`option --format: unknown format '${f}' (auto, csv, raw, keyvalue)`);
    o.format = f;
  }
  if (a.values.has('rows')) o.rows = toRange('rows', /** @type {string} */ (a.values.get('rows')), true);
  if (a.values.has('time')) o.timeRange = toRange('time', /** @type {string} */ (a.values.get('time')), false);
  if (a.values.has('time-column')) {
    const v = /** @type {string} */ (a.values.get('time-column'));
    if (/^[-+]/.test(v)) throw new UsageError(`option --time-column: '${v}' is neither a 0-based column index nor a column name`);
    o.time = toColumn(v);
  }
  return o;
}
