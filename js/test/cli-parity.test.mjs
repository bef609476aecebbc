// One CLI by construction: the Node CLI runs the C++ CLI compiled to wasm
// (js/src/cli/wasm-cli.js) for every command the native one has, so both must
// print the same bytes on stdout and stderr and end with the same status, for
// good input and bad, text and JSON, usage errors, --help and --version. The
// native binary comes from MAGCAL_NATIVE_CLI (scripts/test-js.sh finds
// build/bin/magcal).
import test from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { copyFileSync, mkdirSync, mkdtempSync, readFileSync, writeFileSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

const bin = fileURLToPath(new URL('../bin/magcal.js', import.meta.url));
const native = process.env.MAGCAL_NATIVE_CLI;
const skip = !native && 'MAGCAL_NATIVE_CLI not set';
const dir = mkdtempSync(join(tmpdir(), 'magcal-parity-'));
const example = (f) => fileURLToPath(new URL(`../../examples/data/${f}`, import.meta.url));
const opts = (input) => ({ cwd: dir, input, maxBuffer: 64 << 20 });
const js = (args, input) => spawnSync(process.execPath, [bin, ...args], opts(input));
const nat = (args, input) => spawnSync(/** @type {string} */ (native), args, opts(input));

// The numbers a command prints may differ in their last digits, and only
// there: the native CLI's sin, cos, atan2, exp and log are glibc's, the wasm
// build's musl's (every other operation is the same IEEE arithmetic:
// docs/toolchain.md). Everything else, and all of stderr, is compared byte
// for byte.
const NUMBER = /[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?/g;
/** The printed step of a number with a fraction or exponent: 1e-6 for "1.234567", 0.1 for "1.2345e+03"; 0 for an integer (a count). */
function printedStep(/** @type {string} */ t) {
  const m = /(?:\.(\d*))?(?:[eE]([+-]?\d+))?$/.exec(t);
  if (!m || (m[1] === undefined && m[2] === undefined)) return 0;
  return 10 ** (-(m[1]?.length ?? 0) + Number(m[2] ?? 0));
}
/** Equal but for numbers that agree to 1e-12 (relative, or absolute near 0) or within one printed step. */
function sameButDigits(/** @type {string} */ a, /** @type {string} */ b) {
  if (a === b) return true;
  if (a.split(NUMBER).join('\0') !== b.split(NUMBER).join('\0')) return false;
  const na = a.match(NUMBER) ?? [], nb = b.match(NUMBER) ?? [];
  return na.length === nb.length && na.every((t, i) => {
    // The same text is equal even where it is no finite number (a hash's "7e930").
    if (t === nb[i]) return true;
    const x = Number(t), y = Number(nb[i]);
    return Math.abs(x - y) <= 1e-12 * Math.max(Math.abs(x), Math.abs(y), 1) ||
      Math.abs(x - y) <= 1.000001 * Math.max(printedStep(t), printedStep(nb[i]));
  });
}

/**
 * Runs `args` in both CLIs: the same exit status, stderr byte for byte,
 * stdout byte for byte but for the last digits of numbers; the files named in
 * `outputs` as stdout.
 */
function same(args, { input, outputs = [] } = {}) {
  const what = `magcal ${args.join(' ')}`;
  const n = nat(args, input);
  const nOut = outputs.map((f) => (existsSync(join(dir, f)) ? readFileSync(join(dir, f), 'utf8') : null));
  const j = js(args, input);
  const jOut = outputs.map((f) => (existsSync(join(dir, f)) ? readFileSync(join(dir, f), 'utf8') : null));
  assert.equal(j.status, n.status, `${what}: exit status (stderr: ${j.stderr})`);
  assert.ok(j.stderr.equals(n.stderr), `${what}: stderr differs\n--- native\n${n.stderr}\n--- node\n${j.stderr}`);
  assert.ok(sameButDigits(n.stdout.toString(), j.stdout.toString()),
    `${what}: stdout differs\n--- native\n${n.stdout.subarray(0, 3000)}\n--- node\n${j.stdout.subarray(0, 3000)}`);
  outputs.forEach((f, i) => assert.ok(nOut[i] !== null && jOut[i] !== null && sameButDigits(nOut[i], jOut[i]), `${what}: ${f} differs`));
  return { n, j };
}

/** The usage lines of commands only one CLI has (history natively; capture, app, send in Node). */
const ownCommands = /^ {2}(history|capture|app|send)\b.*\n/gm;

test('setup: inputs for both CLIs', { skip }, () => {
  copyFileSync(example('capture.csv'), join(dir, 'capture.csv'));
  copyFileSync(example('rig-session.csv'), join(dir, 'rig.csv'));
  writeFileSync(join(dir, 'bad.csv'), 'azimuth_deg,x,y\n0,1,2\n0,foo,3\n0,4,5,6\n');
  writeFileSync(join(dir, 'notjson.json'), '{"schema": "magcal.calibration", "K": [1, 2');
  writeFileSync(join(dir, 'empty.csv'), '');
});

test('--version, help and usage', { skip }, () => {
  // The program's usage: the same but for the lines of the commands only one CLI has.
  for (const args of [[], ['nosuch'], ['--help'], ['help']]) {
    const n = nat(args), j = js(args);
    assert.equal(j.status, n.status, args.join(' '));
    for (const k of ['stdout', 'stderr']) assert.equal(j[k].toString().replace(ownCommands, ''), n[k].toString().replace(ownCommands, ''), `${args.join(' ')}: ${k}`);
  }
  assert.match(js(['--help']).stdout.toString(), /^ {2}capture --port P\b/m);
  for (const args of [['--version'], ['version'], ['version', 'extra'], ['help', 'calibrate'], ['help', 'verify'],
    ['calibrate', '--help'], ['apply', '-h'], ['simulate', '--help'], ['verify', '--help'], ['evaluate', '--help'],
    ['completion'], ['completion', 'zsh'], ['version', '--errors', 'json', '--bogus']])
    same(args);
});

test('calibrate: text report, --json, --out, stdin, options', { skip }, () => {
  same(['calibrate', 'capture.csv']);
  same(['calibrate', 'capture.csv', '--json', '--out', 'cal.json'], { outputs: ['cal.json'] });
  same(['calibrate', '-', '--method', 'mse', '--fit', 'direct'], { input: readFileSync(join(dir, 'capture.csv')) });
  same(['calibrate', 'capture.csv', '--radius', 'unit', '--k-form', 'document', '--bias', 'harmonic', '--no-outliers']);
  same(['calibrate', 'capture.csv', '--rows', '2:1500', '--min-coverage', '30']);
  same(['calibrate', 'capture.csv', '--sets', 'turns']);
  same(['calibrate', 'rig.csv', '--document', '--json']);
});

test('calibrate: bad input, bad options and usage errors, as text and as --errors json', { skip }, () => {
  for (const errors of [[], ['--errors', 'json']]) {
    for (const args of [['bad.csv'], ['none.csv'], ['empty.csv'], ['capture.csv', '--bogus'], ['capture.csv', '--method', 'best'],
      ['capture.csv', '--min-coverage', '400'], ['capture.csv', '--outlier-sigma', '0'], ['capture.csv', '--radius', '-2'],
      ['capture.csv', '--radius', 'big'], ['capture.csv', '--max-iterations', '1e3'], ['capture.csv', '--rows', '9:3'],
      ['capture.csv', '--delimiter', '*'], ['capture.csv', '--x', '-1'], [], ['a.csv', 'b.csv'], ['capture.csv', '--json=yes'],
      ['capture.csv', '--out'], ['capture.csv', '--out', 'capture.csv'], ['capture.csv', '--out', 'nodir/cal.json']])
      same(['calibrate', ...args, ...errors]);
  }
  same(['calibrate', 'capture.csv', '--errors', 'xml']);
});

test('apply and verify', { skip }, () => {
  same(['calibrate', 'capture.csv', '--out', 'cal.json']);
  same(['calibrate', 'rig.csv', '--out', 'rigcal.json']);
  same(['apply', '--calibration', 'cal.json', 'capture.csv']);
  same(['apply', '--calibration', 'cal.json', '-', '--heading', '45'], { input: readFileSync(join(dir, 'capture.csv')) });
  same(['apply', '--calibration', 'cal.json', 'capture.csv', '--track', '--track-method', 'window']);
  same(['verify', '--calibration', 'rigcal.json', 'rig.csv', '--reference', 'encoder']);
  same(['verify', '--calibration', 'rigcal.json', 'rig.csv', '--reference', 'encoder', '--json', '--zero', 'azimuth', '--bins', '8']);
  for (const errors of [[], ['--errors', 'json']]) {
    for (const args of [['apply', 'capture.csv'], ['apply', '--calibration', 'none.json', 'capture.csv'],
      ['apply', '--calibration', 'notjson.json', 'capture.csv'], ['apply', '--calibration', 'cal.json', 'bad.csv'],
      ['apply', '--calibration', 'cal.json', 'capture.csv', '--heading', 'north'],
      ['apply', '--calibration', 'cal.json', 'capture.csv', '--track', '--heading', '0'],
      ['verify', '--calibration', 'rigcal.json', 'rig.csv'], ['verify', '--calibration', 'rigcal.json', 'rig.csv', '--reference', 'nope'],
      ['verify', '--calibration', 'rigcal.json', 'rig.csv', '--reference', 'encoder', '--zero', 'median'],
      ['verify', '--calibration', 'rigcal.json', 'rig.csv', '--reference', 'encoder', '--reference-scale', '0']])
      same([...args, ...errors]);
  }
});

test('simulate', { skip }, () => {
  same(['simulate', '--seed', '7', '--samples', '90', '--turns', '2']);
  same(['simulate', '--seed', '3', '--out', 'sim.csv', '--truth-out', 'truth.csv', '--truth', '--drift', '2'], { outputs: ['sim.csv', 'truth.csv'] });
  for (const args of [['--noise', '-1'], ['--seed', 'x'], ['--azimuths', ''], ['--rate-variation', '1'], ['--wobble', '30'], ['extra']])
    same(['simulate', ...args]);
});

/** Runs `args` in a fresh folder of its own for each CLI (a batch's out-dir would be the other's resume record), with the inputs copied in. */
function sameInFolders(name, args, outputs) {
  const run = (/** @type {'n' | 'j'} */ who) => {
    const cwd = join(dir, `${name}-${who}`);
    mkdirSync(cwd, { recursive: true });
    for (const f of ['capture.csv', 'rig.csv', 'bad.csv']) copyFileSync(join(dir, f), join(cwd, f));
    const o = { cwd, maxBuffer: 64 << 20 };
    const r = who === 'n' ? spawnSync(/** @type {string} */ (native), args, o) : spawnSync(process.execPath, [bin, ...args], o);
    return { r, files: outputs.map((f) => (existsSync(join(cwd, f)) ? readFileSync(join(cwd, f), 'utf8') : null)) };
  };
  const n = run('n'), j = run('j');
  const what = `magcal ${args.join(' ')}`;
  assert.equal(j.r.status, n.r.status, `${what}: exit status (stderr: ${j.r.stderr})`);
  assert.ok(j.r.stderr.equals(n.r.stderr), `${what}: stderr differs\n--- native\n${n.r.stderr}\n--- node\n${j.r.stderr}`);
  assert.ok(sameButDigits(n.r.stdout.toString(), j.r.stdout.toString()), `${what}: stdout`);
  outputs.forEach((f, i) => assert.ok(n.files[i] !== null && j.files[i] !== null && sameButDigits(n.files[i], j.files[i]),
    `${what}: ${f} differs\n--- native\n${n.files[i]}\n--- node\n${j.files[i]}`));
  return { n, j };
}

test('batch: the same unit documents, summaries, messages and exit status', { skip }, () => {
  const T = '2026-12-24T12:00:00Z';
  const outputs = ['s.csv', 's.jsonl', 'cal/capture.json', 'cal/rig.json', 'cal/bad.json'];
  const args = ['batch', 'capture.csv', 'rig.csv', 'bad.csv', 'none.csv', '--out-dir', 'cal', '--summary', 's.csv',
    '--summary-jsonl', 's.jsonl', '--fixed-time', T, '--jobs', '1'];
  const { n } = sameInFolders('batch', args, outputs.slice(0, 4));
  const rows = n.files[0].trim().split('\n').map((l) => l.split(','));
  assert.deepEqual(rows.slice(1).map((r) => [r[0], r[13]]), [['capture', 'ok'], ['rig', 'ok'], ['bad', 'failed'], ['none', 'failed']]);
  assert.equal(n.r.status, 3);
  // A rerun: the Node CLI reads the resume record and the hashes as the native one does.
  sameInFolders('batch', args, outputs.slice(0, 4));
  assert.match(readFileSync(join(dir, 'batch-j', 's.csv'), 'utf8'), /\ncapture,capture\.csv,[0-9a-f]{64},.*,skipped,"unchanged since 2026-12-24T12:00:00Z/);
  for (const errors of [[], ['--errors', 'json']]) {
    for (const a of [['capture.csv', '--x', 'nope', '--summary', 'e.csv'], ['--manifest', 'none.csv'], [], ['capture.csv', '--min-grade', 'Z'], ['capture.csv', '--fixed-time', 'noon']])
      same(['batch', ...a, ...errors]);
  }
});

test('what only one CLI has says so: --db, --jobs above 1 and history in Node', { skip }, () => {
  const db = js(['batch', 'capture.csv', '--db', 'x.sqlite']);
  assert.equal(db.status, 1);
  assert.equal(db.stderr.toString(), 'magcal batch: option --db: only in the native magcal: the batch database is SQLite, which the wasm build of the CLI has not; the summaries (--summary, --summary-jsonl) and --out-dir work\n');
  assert.ok(!existsSync(join(dir, 'x.sqlite')));
  const jobs = js(['batch', 'capture.csv', '--jobs', '2']);
  assert.equal(jobs.status, 2);
  assert.match(jobs.stderr.toString(), /^magcal batch: option --jobs: .* \(the Node CLI runs one unit at a time: --jobs 1; the native magcal runs units in parallel\)\n$/);
  const h = js(['history', 'u1', '--db', 'x.sqlite']);
  assert.equal(h.status, 2);
  assert.equal(h.stderr.toString(), 'magcal history: only in the native magcal: the batch database is SQLite, which the wasm build of the CLI has not\n');
  assert.equal(nat(['capture', '--port', '/dev/null']).status, 2, 'the native CLI has no capture');
});
