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
import { runApp } from '../src/cli/app.js';
import { runSend } from '../src/cli/send.js';

const usage = `usage: magcal COMMAND [options]   (magcal COMMAND --help for details)
commands:
  calibrate INPUT     calibrate from a capture (azimuth_deg,x,y CSV or similar)
  apply INPUT         apply a calibration JSON; prints x,y,roll_deg
  simulate            write a simulated capture with known truth
  capture --port P    capture from a serial port into a session file
  verify INPUT        check a calibration against a reference angle column
  app                 serve the calibration page on 127.0.0.1 (or --build DIR)
  send --port P       write a calibration to a device (ACK and read-back)
  version             print the package version
`;
const commands = { calibrate: runCalibrate, apply: runApply, simulate: runSimulate, capture: runCapture, verify: runVerify, app: runApp, send: runSend };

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
  if (cmd === undefined) return process.stderr.write(usage), 2;
  if (cmd === '--help' || cmd === '-h' || cmd === 'help') return process.stdout.write(usage), 0;
  if (cmd === 'version' || cmd === '--version') {
    const pkg = JSON.parse(readFileSync(new URL('../package.json', import.meta.url), 'utf8'));
    return process.stdout.write(`magcal ${pkg.version}\n`), 0;
  }
  const run = Object.hasOwn(commands, cmd) ? commands[/** @type {keyof typeof commands} */ (cmd)] : null;
  if (!run) return process.stderr.write(`magcal: unknown command '${cmd}'\n${usage}`), 2;
  try {
    return await run(rest, createMagcal);
  } catch (e) {
    if (e instanceof UsageError) return process.stderr.write(`magcal ${cmd}: ${e.message}\n`), 2;
    if (e instanceof CliError) return process.stderr.write(`magcal ${cmd}: ${e.message}\n`), 1;
    const err = /** @type {any} */ (e);
    if (err && err.syscall === 'write' && typeof err.code === 'string') return writeFailed(err, cmd), 1;
    // A library error that no command turned into its own message: still one line, with its code.
    if (err && err.name === 'MagcalError') return process.stderr.write(`magcal ${cmd}: ${err.message} (${err.code})\n`), 1;
    throw e;
  }
}

process.exitCode = await main(process.argv.slice(2));
