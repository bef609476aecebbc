#!/usr/bin/env node
// magcal (Node): the C++ CLI compiled to wasm (js/src/cli/wasm-cli.js) runs
// every command it implements, so both CLIs are one program with one set of
// handlers, checks and messages. Only what needs Node is JS: capture and send
// (a serial port), app (the page's server), and reading a capture session
// for magcal calibrate SESSION.json (the session format is the JS package's).
import { closeSync, openSync, readFileSync, readSync } from 'node:fs';
import { runWasmCli } from '../src/cli/wasm-cli.js';

/** @type {Record<string, () => Promise<(argv: string[], load: () => Promise<any>) => Promise<number>>>} */
const nodeOnly = {
  capture: async () => (await import('../src/cli/capture.js')).runCapture,
  send: async () => (await import('../src/cli/send.js')).runSend,
  app: async () => (await import('../src/cli/app.js')).runApp,
};

const loadMagcal = async () => (await import('../src/index.node.js')).createMagcal();

/** @param {string} cmd @param {string[]} rest */
async function runNodeOnly(cmd, rest) {
  const [{ UsageError }, { CliError, fail }] = await Promise.all([import('../src/cli/args.js'), import('../src/cli/errors.js')]);
  // A closed pipe (magcal capture ... | head) ends the output, not in a crash;
  // any other failed write (a full disk) is an error with the system's reason.
  const writeFailed = (/** @type {any} */ e) => {
    if (e && e.code === 'EPIPE') process.exit(0);
    process.stderr.write(`magcal ${cmd}: cannot write to stdout: ${e && e.message ? e.message : e}\n`);
    process.exit(1);
  };
  process.stdout.on('error', writeFailed);
  try {
    return await (await nodeOnly[cmd]())(rest, loadMagcal);
  } catch (e) {
    if (e instanceof UsageError) return fail(cmd, e.message, 2);
    if (e instanceof CliError) return fail(cmd, e.message, 1);
    const err = /** @type {any} */ (e);
    if (err && err.syscall === 'write' && typeof err.code === 'string') return writeFailed(err), 1;
    // A library error that no command turned into its own message: still one line, with its code.
    if (err && err.name === 'MagcalError') return fail(cmd, `${err.message} (${err.code})`, 1);
    throw e;
  }
}

/** True when `path` is a file whose text starts with '{' (a session; a capture is never JSON). */
function looksLikeJson(/** @type {string} */ path) {
  if (path === '-') return false;
  try {
    const fd = openSync(path, 'r');
    const buf = Buffer.alloc(256);
    const n = readSync(fd, buf, 0, buf.length, 0);
    closeSync(fd);
    return buf.subarray(0, n).toString('utf8').replace(/^\uFEFF/, '').trimStart().startsWith('{');
  } catch {
    return false; // the CLI reports what is wrong with the file
  }
}

/**
 * magcal calibrate SESSION.json: the operands that are sessions, read with
 * the JS package into sets the C++ calibrates (cli/preset_input.hpp). The
 * operands are found with the definition's options (those taking a value).
 * @param {string[]} rest the arguments after "calibrate"
 */
async function sessionPresets(rest) {
  if (!rest.some((a) => !a.startsWith('--') && looksLikeJson(a))) return [];
  const doc = JSON.parse(readFileSync(new URL('../dist/commands.json', import.meta.url), 'utf8'));
  const calibrate = doc.commands.find((/** @type {any} */ c) => c.name === 'calibrate');
  const takesValue = new Set([...calibrate.options, ...doc.global_options].filter((o) => 'value' in o).map((o) => o.name));
  const operands = [];
  for (let i = 0; i < rest.length; i++) {
    const a = rest[i];
    if (a === '--') { operands.push(...rest.slice(i + 1)); break; }
    if (a.startsWith('--')) { if (!a.includes('=') && takesValue.has(a.slice(2))) i++; continue; }
    operands.push(a);
  }
  const sessions = operands.filter(looksLikeJson);
  if (!sessions.length) return [];
  const [{ readSessionFile }, m] = await Promise.all([import('../src/cli/capture.js'), loadMagcal()]);
  return sessions.map((path) => {
    try {
      return { path, sets: /** @type {any} */ (readSessionFile(path, m)).sets };
    } catch (e) {
      const message = String(/** @type {Error} */ (e).message);
      return { path, error: message.startsWith(`${path}: `) ? message.slice(path.length + 2) : message };
    }
  });
}

async function main(/** @type {string[]} */ argv) {
  // magcal help CMD: the command's own usage.
  if (argv[0] === 'help' && argv.length >= 2 && Object.hasOwn(nodeOnly, argv[1])) argv = [argv[1], '--help'];
  const [cmd, ...rest] = argv;
  if (cmd !== undefined && Object.hasOwn(nodeOnly, cmd)) return runNodeOnly(cmd, rest);
  return runWasmCli(argv, cmd === 'calibrate' ? await sessionPresets(rest) : []);
}

process.exitCode = await main(process.argv.slice(2));
