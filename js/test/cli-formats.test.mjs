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

test('real recordings decide (issue 26): time stamps, lines outside --rows, header-less columns, one turn per heading', () => {
  // A time column of ISO 8601 stamps (an R export): read only when asked for.
  const sim = m.simulate({ seed: 5 });
  let stamped = 'time,x,y\n';
  let plain = 'x,y\n';
  let k = 0;
  for (const s of sim.sets)
    for (let i = 0; i < s.x.length; i++, k++) {
      const t = new Date(Date.UTC(2013, 2, 25, 16, 34, 0) + 100 * k).toISOString().replace('T', ' ').replace('Z', '');
      stamped += `${t},${s.x[i]},${s.y[i]}\n`;
      plain += `${s.x[i]},${s.y[i]}\n`;
    }
  writeFileSync(join(dir, 'stamped.csv'), stamped);
  writeFileSync(join(dir, 'plain.csv'), plain);
  const st = run('calibrate', 'stamped.csv', '--sets', 'turns');
  assert.equal(st.status, 0, st.stderr);
  assert.equal(st.stderr, '');
  // 0.1 s per sample: --time 36:72 is samples 360..720, the second heading.
  const sel = run('calibrate', 'stamped.csv', '--sets', 'turns', '--time', '36:71.9', '--json');
  assert.equal(sel.status, 0, sel.stderr);
  const doc = JSON.parse(sel.stdout);
  assert.equal(doc.report.input.samples, 360);
  assert.equal(doc.report.input.unselected, sim.sets.length * 360 - 360);
  // The turns of one turn per heading are the headings, each one turn.
  const tr = run('calibrate', 'plain.csv', '--sets', 'turns');
  assert.equal(tr.status, 0, tr.stderr);
  assert.equal(tr.stdout.match(/^\s+turn \d+\s/gm).length, 8);
  assert.doesNotMatch(tr.stdout, /^\s+turn \d+\s.*\s0\s+\d+\.\d+\s+\d+\.\.\d+$/m);
  // Lines outside --rows are their own count, not blank or comment lines.
  const rows = run('calibrate', 'plain.csv', '--rows', '2:1441');
  assert.equal(rows.status, 0, rows.stderr);
  assert.match(rows.stdout, /^input: 2881 lines: 1440 samples in 1 azimuth sets, 0 blank or comment, 1440 outside --rows\/--time, 1 header, 0 rejected$/m);
  // Header-less lines of 4 numbers: one usage error naming what to choose.
  writeFileSync(join(dir, 'four.csv'), Array.from({ length: 20 }, (_, i) => `${i},${2 * i},3,4`).join('\n') + '\n');
  const four = run('calibrate', 'four.csv');
  assert.equal(four.status, 2);
  assert.equal(four.stderr, 'magcal calibrate: four.csv:1: 4 columns and no header: cannot tell which hold x and y (or an azimuth); choose them by 0-based index, 0 to 3: --x N --y N [--azimuth N]\n');
  const fj = run('calibrate', 'four.csv', '--errors', 'json');
  assert.equal(JSON.parse(fj.stderr).code, 'USAGE_ERROR');
});
