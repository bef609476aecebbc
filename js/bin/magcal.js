#!/usr/bin/env node
// magcal (Node): the C++ CLI compiled to wasm (js/src/cli/wasm-cli.js) runs
// every command it implements, so both CLIs are one program with one set of
// handlers, checks and messages. Only what needs Node is JS: capture and send
// (a serial port) and app (the page's server). A capture session given to
// magcal calibrate is read by the C++ too (cli/session_input.hpp).
import { readFileSync } from 'node:fs';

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

/**
 * `magcal --version` (or `magcal version`) alone: the C++ CLI's own answer,
 * saved by the build (dist/version.txt, scripts/build-wasm.sh), so that a rig
 * script's version check costs a Node start-up, not the compile of the CLI
 * module. Null when the file is missing: the module is asked instead.
 * @param {string[]} argv
 */
function savedVersion(argv) {
  if (argv.length !== 1 || (argv[0] !== '--version' && argv[0] !== 'version')) return null;
  try {
    return readFileSync(new URL('../dist/version.txt', import.meta.url));
  } catch {
    return null;
  }
}

async function main(/** @type {string[]} */ argv) {
  const version = savedVersion(argv);
  if (version) return process.stdout.write(version), 0;
  // magcal help CMD: the command's own usage.
  if (argv[0] === 'help' && argv.length >= 2 && Object.hasOwn(nodeOnly, argv[1])) argv = [argv[1], '--help'];
  const [cmd, ...rest] = argv;
  if (cmd !== undefined && Object.hasOwn(nodeOnly, cmd)) return runNodeOnly(cmd, rest);
  return (await import('../src/cli/wasm-cli.js')).runWasmCli(argv);
}

process.exitCode = await main(process.argv.slice(2));
