/**
 * The native CLI's strict argument rules (cli/args.cpp), for the commands
 * only the Node CLI has (capture, send, app): the rest run the C++ CLI itself.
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
