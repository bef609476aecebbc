import test from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { calibrationFromJSON } from '../src/index.node.js';

const bin = fileURLToPath(new URL('../bin/magcal.js', import.meta.url));
const dir = mkdtempSync(join(tmpdir(), 'magcal-cli-'));
const run = (...args) => spawnSync(process.execPath, [bin, ...args], { encoding: 'utf8', cwd: dir });

test('simulate -> calibrate --out -> apply', () => {
  const sim = run('simulate', '--seed', '3', '--azimuths', '0,90,180,270', '--out', 'cap.csv');
  assert.equal(sim.status, 0, sim.stderr);
  const csv = readFileSync(join(dir, 'cap.csv'), 'utf8').split('\n');
  assert.equal(csv[0], 'azimuth_deg,x,y');
  assert.equal(csv.length, 4 * 360 + 2);
  const cal = run('calibrate', 'cap.csv', '--method', 'mse', '--fit', 'lsq', '--out', 'cal.json');
  assert.equal(cal.status, 0, cal.stderr);
  assert.match(cal.stdout, /^magcal calibration of cap\.csv\ninput: 1441 lines: 1440 samples in 4 azimuth sets, 0 blank or comment, 1 header, 0 rejected/);
  assert.match(cal.stdout, /quality: [A-F]/);
  const doc = calibrationFromJSON(readFileSync(join(dir, 'cal.json'), 'utf8'));
  assert.equal(doc.options.method, 'mse');
  const json = run('calibrate', 'cap.csv', '--method=mse', '--fit=lsq', '--json');
  assert.equal(json.stdout, readFileSync(join(dir, 'cal.json'), 'utf8'));
  const app = run('apply', '--calibration', 'cal.json', 'cap.csv');
  assert.equal(app.status, 0, app.stderr);
  const rows = app.stdout.trim().split('\n');
  assert.equal(rows[0], 'x,y,roll_deg');
  assert.equal(rows.length, 1441);
  assert.match(rows[1], /^-?[\d.e+-]+,-?[\d.e+-]+,-?\d+\.\d{6}$/);
});

test('stdin input, --help and version', () => {
  const csv = run('simulate', '--seed', '4').stdout;
  const r = spawnSync(process.execPath, [bin, 'calibrate', '-', '--json'], { input: csv, encoding: 'utf8' });
  assert.equal(r.status, 0, r.stderr);
  assert.equal(JSON.parse(r.stdout).schema, 'magcal.calibration');
  assert.match(run('--help').stdout, /calibrate INPUT/);
  assert.match(run('calibrate', '--help').stdout, /--k-form/);
  assert.match(run('version').stdout, /^magcal \d+\.\d+\.\d+/);
});

test('--version alone prints the answer the build saved from the CLI module, byte for byte the module\'s own', () => {
  const saved = readFileSync(new URL('../dist/version.txt', import.meta.url), 'utf8');
  const wasmCli = new URL('../src/cli/wasm-cli.js', import.meta.url).href;
  for (const arg of ['--version', 'version']) {
    // The module itself, past bin/magcal.js's shortcut.
    const fromModule = spawnSync(process.execPath, ['--input-type=module', '-e',
      `const { runWasmCli } = await import(${JSON.stringify(wasmCli)}); process.exitCode = await runWasmCli([${JSON.stringify(arg)}]);`],
    { encoding: 'utf8' });
    assert.equal(fromModule.status, 0, fromModule.stderr);
    assert.equal(fromModule.stdout, saved, arg);
    const r = run(arg);
    assert.equal(r.status, 0, r.stderr);
    assert.equal(r.stdout, saved, arg);
  }
  // With anything else on the line the module answers, as before.
  const extra = run('version', 'extra');
  assert.notEqual(extra.status, 0);
});

test('errors: usage exits 2, bad data exits 1, both say where', () => {
  let r = run('calibrate');
  assert.equal(r.status, 2);
  assert.match(r.stderr, /expected one INPUT file/);
  r = run('calibrate', 'x.csv', '--metod', 'mse');
  assert.equal(r.status, 2);
  assert.match(r.stderr, /unknown option --metod/);
  r = run('calibrate', 'x.csv', '--method', 'best');
  assert.match(r.stderr, /option --method: unknown value 'best'/);
  r = run('calibrate', 'missing.csv');
  assert.equal(r.status, 1);
  assert.match(r.stderr, /missing\.csv: cannot open/);
  r = run('frobnicate');
  assert.equal(r.status, 2);
  writeFileSync(join(dir, 'bad.csv'), 'azimuth_deg,x,y\n0,1,2\n0,abc,3\n0,4\n');
  r = run('calibrate', 'bad.csv');
  assert.equal(r.status, 1);
  assert.match(r.stderr, /bad\.csv:3: .*\(PARSE_ERROR\)/);
  assert.match(r.stderr, /bad\.csv:4: /);
  assert.match(r.stderr, /TOO_FEW_SAMPLES/);
  writeFileSync(join(dir, 'future.json'), JSON.stringify({ schema: 'magcal.calibration', version: 99, K: [[1, 0], [0, 1]], b: [0, 0] }));
  r = run('apply', '--calibration', 'future.json', 'bad.csv');
  assert.equal(r.status, 1);
  assert.match(r.stderr, /version 99 is newer than this library \(\d+\) \(SCHEMA_ERROR\)/);
  r = run('simulate', '--samples', '3');
  assert.equal(r.status, 2);
  assert.match(r.stderr, /option --samples: 3 is out of range/);
});

test('both CLIs: help CMD, -- ends options, output errors and bad option values are errors', { skip: false }, () => {
  const native = process.env.MAGCAL_NATIVE_CLI;
  const clis = [(...a) => run(...a)];
  if (native) clis.push((...a) => spawnSync(native, a, { encoding: 'utf8', cwd: dir }));
  writeFileSync(join(dir, '-dash.csv'), readFileSync(new URL('../../examples/data/capture.csv', import.meta.url)));
  for (const cli of clis) {
    const h = cli('help', 'apply');
    assert.equal(h.status, 0);
    assert.match(h.stdout, /^usage: magcal apply --calibration FILE\.json INPUT/);
    const d = cli('calibrate', '--', '-dash.csv');
    assert.equal(d.status, 0, d.stderr);
    assert.match(d.stdout, /^magcal calibration of -dash\.csv\ninput: 2881 lines: 2880 samples in 8 azimuth sets/);
    const x = cli('calibrate', '--x', '-1', '--', '-dash.csv');
    assert.equal(x.status, 2);
    assert.match(x.stderr, /option --x: '-1' is neither a 0-based column index nor a column name/);
    const same = cli('calibrate', '--out', join(dir, '-dash.csv'), '--', join(dir, '-dash.csv'));
    assert.equal(same.status, 2);
    assert.match(same.stderr, /is the input file; refusing to write the calibration over it/);
    // The delimiter rule is the core's in both CLIs: a quote or a star cannot
    // separate numbers, a pipe can.
    for (const bad of ['"', '*', '1', 'e']) {
      const r = cli('calibrate', '--delimiter', bad, '--', '-dash.csv');
      assert.equal(r.status, 2, bad);
      assert.ok(r.stderr.includes(`option --delimiter: '${bad}' is not a single separator character`), r.stderr);
    }
    assert.equal(cli('calibrate', '--delimiter', '|', '--', '-dash.csv').status, 1); // accepted; the file is comma-separated
  }
});
