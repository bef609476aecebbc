/**
 * The command line as cli/commands.json defines it (copied into dist/ by
 * scripts/build-wasm.sh), for the commands only the Node CLI has (capture,
 * send, app) and for finding calibrate's operands; every other command is the
 * C++ CLI's (cli/definition.cpp reads the same file).
 * @module magcal/cli/definition
 */
import { readFileSync } from 'node:fs';
import { UsageError, parseArgs } from './args.js';
import { noteFile, setErrorFormat } from './errors.js';

const THIS_CLI = 'node';
const forThisCli = (/** @type {any} */ entry) => typeof entry !== 'object' || (entry.only ?? THIS_CLI) === THIS_CLI;

/** "  LEFT" padded to `column`, or followed by three spaces when it is longer. */
function usageLine(/** @type {string} */ left, /** @type {number} */ column) {
  const s = `  ${left}`;
  return s + (s.length + 2 <= column ? ' '.repeat(column - s.length) : '   ');
}

/** "usage: magcal SYNOPSIS", one line per alternative of a synopsis list. @param {string | string[]} synopsis */
const synopsisLines = (synopsis) =>
  (Array.isArray(synopsis) ? synopsis : [synopsis]).map((s, i) => `${i === 0 ? 'usage:' : '      '} magcal ${s}\n`).join('');

/** @param {any} o @param {number} column */
function optionUsage(o, column) {
  if (o.usage === null) return '';  // listed on another option's line
  let left = o.usage ?? '';
  // The commands whose usage is printed from here set no core option, so
  // every choice they take is listed in the definition (the others' come
  // from the core's table, cli/definition.cpp).
  if (!left) left = `--${o.name}${'value' in o ? ` ${o.choices ? o.choices.join('|') : o.value}` : ''}`;
  const help = o.help ?? [];
  if (!help.length) return `  ${left}\n`;
  return help.map((h, i) => `${i === 0 ? usageLine(left, column) : ' '.repeat(column)}${h}\n`).join('');
}

/** @param {any} c @param {any[]} globals */
function commandOf(c, globals) {
  const d = {
    name: /** @type {string} */ (c.name),
    summarySynopsis: c.summary_synopsis ?? c.name,
    summary: c.summary ?? '',
    operands: c.operands ?? 0,
    operandFile: c.operand_complete === 'file',
    /** @type {Record<string, boolean>} option name -> takes a value */
    spec: {},
    /** @type {Set<string>} options whose value is a path */
    fileOptions: new Set(),
    usage: '',
  };
  if (c.own_options) return d;
  const column = c.column ?? 28;
  let usage = synopsisLines(c.synopsis);
  for (const line of c.description ?? []) if (forThisCli(line)) usage += `${typeof line === 'string' ? line : line.text}\n`;
  for (const o of [...c.options, ...globals]) {
    if (!forThisCli(o)) continue;
    d.spec[o.name] = 'value' in o;
    if (o.complete === 'file') d.fileOptions.add(o.name);
    usage += optionUsage(o, column);
  }
  for (const line of c.epilogue ?? []) usage += `${line}\n`;
  d.usage = usage;
  return d;
}

const doc = JSON.parse(readFileSync(new URL('../../dist/commands.json', import.meta.url), 'utf8'));
const globals = doc.global_options ?? [];
/** The commands of this CLI, in the definition's order. */
export const commands = doc.commands.filter(forThisCli).map((/** @type {any} */ c) => commandOf(c, globals));
/** @param {string} name */
const findCommand = (name) => commands.find((c) => c.name === name) ?? null;

/**
 * The start every command shares: parses `argv` against the command's
 * options, sets the error format (--errors), notes the files it names,
 * checks the number of operands. Returns null after printing --help.
 * @param {string} name @param {string[]} argv
 */
export function beginCommand(name, argv) {
  const def = findCommand(name);
  if (!def) throw new UsageError('not a command of this CLI');
  // --errors first, so that a usage error is reported in the form asked for.
  for (let i = 0; i < argv.length && argv[i] !== '--'; i++)
    if (argv[i] === '--errors=json' || (argv[i] === '--errors' && argv[i + 1] === 'json')) setErrorFormat('json');
  let a;
  try {
    a = parseArgs(argv, def.spec);
  } catch (e) {
    if (e instanceof UsageError) throw new UsageError(`${e.message}\n${def.usage}`);
    throw e;
  }
  const errors = a.values.get('errors');
  if (errors !== undefined && errors !== 'text' && errors !== 'json') throw new UsageError(`option --errors: '${errors}' is not text or json`);
  for (const o of def.fileOptions) if (a.values.has(o)) noteFile(/** @type {string} */ (a.values.get(o)));
  if (def.operandFile) for (const p of a.positional) noteFile(p);
  if (a.help) {
    process.stdout.write(def.usage);
    return null;
  }
  if (a.positional.length !== def.operands) {
    if (def.operands === 0) throw new UsageError(`unexpected argument '${a.positional[0]}'`);
    throw new UsageError(`expected one INPUT file\n${def.usage}`);
  }
  return { ...a, usage: def.usage };
}

/**
 * The parsed options as one object, flags true and values as strings, for
 * commands written against that shape.
 * @param {ReturnType<typeof parseArgs>} a
 * @returns {Record<string, any>}
 */
export function optionValues(a) {
  /** @type {Record<string, any>} */
  const v = {};
  for (const f of a.flags) v[f] = true;
  for (const [k, x] of a.values) v[k] = x;
  return v;
}
