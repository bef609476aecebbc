// --format, --sets turns, --rows, --time and labelled azimuths through the
// Node CLI, and the native one when MAGCAL_NATIVE_CLI names it: both must
// print the same bytes.
import test from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { m } from './helpers/setup.js';

const bin = fileURLToPath(new URL('../bin/magcal.js', import.meta.url));
const data = (f) => fileURLToPath(new URL(`../../examples/data/${f}`, import.meta.url));
const dir = mkdtempSync(join(tmpdir(), 'magcal-formats-'));
const clis = [(...a) => spawnSync(process.execPath, [bin, ...a], { encoding: 'utf8', cwd: dir })];
if (process.env.MAGCAL_NATIVE_CLI) clis.push((...a) => spawnSync(process.env.MAGCAL_NATIVE_CLI, a, { encoding: 'utf8', cwd: dir }));

/**
 * Runs every CLI; asserts they agree byte for byte (the JSON's numbers only
 * to the native/wasm tolerance, as js/test/cli.test.mjs checks them); returns
 * the first's result.
 */
function run(...args) {
  const r = clis.map((c) => c(...args));
  for (const o of r.slice(1)) {
    assert.equal(o.status, r[0].status, args.join(' '));
    if (!args.includes('--json')) assert.equal(o.stdout, r[0].stdout, args.join(' '));
    assert.equal(o.stderr, r[0].stderr, args.join(' '));
  }
  return r[0];
}

test('labelled key-value log: sets named by label, with their rows', () => {
  const r = run('calibrate', data('labelled-keyvalue.txt'));
  assert.equal(r.status, 0, r.stderr);
  assert.match(r.stdout, /^\s+set\s+samples .* rows$/m);
  assert.match(r.stdout, /^\s+north\s+120\s.*\s1\.\.120$/m);
  assert.match(r.stdout, /^northwest\s+120\s.*\s841\.\.960$/m);
  assert.match(r.stdout, /azimuth angles unknown/);
  assert.doesNotMatch(r.stdout, /nan/i);
  const j = run('calibrate', data('labelled-keyvalue.txt'), '--rows', '121:480', '--json');
  const doc = JSON.parse(j.stdout);
  assert.deepEqual(doc.report.azimuths.map((a) => a.label), ['northeast', 'east', 'southeast']);
  assert.deepEqual(doc.report.azimuths[0].rows, [121, 240]);
  assert.equal(doc.report.azimuths[0].azimuth_deg, null);
  const t = run('calibrate', data('labelled-keyvalue.txt'), '--time', '20:', '--time-column', 't', '--json');
  assert.equal(JSON.parse(t.stdout).report.azimuths[0].label, 'northeast');
});

test('MotionCal Raw: log with --sets turns; bad option values', () => {
  const r = run('calibrate', data('motioncal-raw.txt'), '--sets', 'turns');
  assert.equal(r.status, 0, r.stderr);
  assert.match(r.stdout, /^\s+turn 1\s+\d+\s.*\s2\.\.\d+$/m);
  assert.match(r.stdout, /^\s+turn 8\s/m);
  const csv = run('calibrate', data('motioncal-raw.txt'), '--format', 'csv');
  assert.equal(csv.status, 1);
  assert.match(csv.stderr, /motioncal-raw\.txt:2: neither a header nor numbers/);
  for (const [args, re] of [
    [['--rows', '9:3'], /option --rows: 9 is after 3/],
    [['--rows', '5'], /option --rows: '5' is not FIRST:LAST/],
    [['--rows', '0:'], /option --rows: 0 is out of range/],
    [['--time', 'x:'], /option --time: 'x' is not a finite number/],
    [['--sets', 'yaw'], /option --sets: unknown value 'yaw' \(azimuth, turns\)/],
    [['--format', 'nmea'], /option --format: unknown format 'nmea'/],
  ]) {
    const b = run('calibrate', data('motioncal-raw.txt'), ...args);
    assert.equal(b.status, 2, args.join(' '));
    assert.match(b.stderr, re);
  }
  const nt = run('calibrate', data('motioncal-raw.txt'), '--time', '1:2');
  assert.equal(nt.status, 1);
  assert.match(nt.stderr, /a time selection needs a time column/);
});

test('several rotation planes: the error names the rows and the suggested --rows works', () => {
  const a = m.simulate({ seed: 21, startRollDeg: 0, azimuthsDeg: [0, 90, 180, 270] });
  const b = m.simulate({ seed: 22, startRollDeg: 0, azimuthsDeg: [0, 90, 180, 270], scaleX: 0.5, scaleY: 1, softIronAngleDeg: -40, hardIron: [-2500, 2500] });
  let text = 'x,y\n';
  for (const sim of [a, b]) for (const s of sim.sets) for (let i = 0; i < s.x.length; i++) text += `${s.x[i]},${s.y[i]}\n`;
  writeFileSync(join(dir, 'planes.csv'), text);
  const r = run('calibrate', 'planes.csv', '--sets', 'turns');
  assert.equal(r.status, 1);
  assert.match(r.stderr, /the fit breaks down at rows \d+\.\.\d+.*\(NOT_ELLIPSE\)/);
  const rows = r.stderr.match(/--rows (\d+:\d+)/)[1];
  const ok = run('calibrate', 'planes.csv', '--sets', 'turns', '--rows', rows);
  assert.equal(ok.status, 0, ok.stderr);
});
