#!/usr/bin/env node
// magcal (Node): the native CLI's commands, options and JSON, on the wasm core.
import { readFileSync } from 'node:fs';
import { createMagcal } from '../src/index.node.js';
import { UsageError } from '../src/cli/args.js';
import { CliError } from '../src/cli/input.js';
import { runCalibrate } from '../src/cli/calibrate.js';
import { runApply } from '../src/cli/apply.js';
import { runSimulate } from '../src/cli/simulate.js';
import { runCapture } from '../src/cli/capture.js';
import { runVerify } from '../src/cli/verify.js';
import { bashCompletion, beginCommand, findCommand, programUsage } from '../src/cli/definition.js';
import { fail } from '../src/cli/errors.js';
import { runApp } from '../src/cli/app.js';
import { runSend } from '../src/cli/send.js';

// The implementations of the definition's commands (cli/commands.json).
const runners = {
  calibrate: runCalibrate, apply: runApply, simulate: runSimulate, capture: runCapture, verify: runVerify,
  app: runApp, send: runSend, completion: runCompletion, version: runVersion,
};

/** @param {string[]} argv */
async function runVersion(argv) {
  if (!beginCommand('version', argv)) return 0;
  const pkg = JSON.parse(readFileSync(new URL('../package.json', import.meta.url), 'utf8'));
  return process.stdout.write(`magcal ${pkg.version}\n`), 0;
}

/** @param {string[]} argv */
async function runCompletion(argv) {
  const a = beginCommand('completion', argv);
  if (!a) return 0;
  if (a.positional[0] !== 'bash') throw new UsageError(`'${a.positional[0]}': only bash is supported`);
  return process.stdout.write(bashCompletion()), 0;
}

// A closed pipe (magcal apply ... | head) ends the output, not in a crash;
// any other failed write (a full disk) is an error with the system's reason.
const writeFailed = (/** @type {any} */ e, cmd = process.argv[2] ?? '') => {
  if (e && e.code === 'EPIPE') process.exit(0);
  process.stderr.write(`magcal ${cmd}: cannot write to stdout: ${e && e.message ? e.message : e}\n`);
  process.exit(1);
};
process.stdout.on('error', writeFailed);

async function main(argv) {
  // magcal help CMD: the command's own usage.
  if (argv[0] === 'help' && argv.length >= 2 && argv[1] !== 'help') argv = [argv[1], '--help'];
  const [cmd, ...rest] = argv;
  if (cmd === undefined) return process.stderr.write(programUsage), 2;
  if (cmd === '--help' || cmd === '-h' || cmd === 'help') return process.stdout.write(programUsage), 0;
  if (cmd === '--version') return runVersion([]);
  const run = findCommand(cmd) && Object.hasOwn(runners, cmd) ? runners[/** @type {keyof typeof runners} */ (cmd)] : null;
  if (!run) return process.stderr.write(`magcal: unknown command '${cmd}'\n${programUsage}`), 2;
  try {
    return await run(rest, createMagcal);
  } catch (e) {
    if (e instanceof UsageError) return fail(cmd, e.message, 2);
    if (e instanceof CliError) return fail(cmd, e.message, 1);
    const err = /** @type {any} */ (e);
    if (err && err.syscall === 'write' && typeof err.code === 'string') return writeFailed(err, cmd), 1;
    // A library error that no command turned into its own message: still one line, with its code.
    if (err && err.name === 'MagcalError') return fail(cmd, `${err.message} (${err.code})`, 1);
    throw e;
  }
}

process.exitCode = await main(process.argv.slice(2));
