// Parity: the JS package (wasm) against the native CLI, on the shared vectors
// in tests/data/ (scripts/make-parity-vectors.sh wrote them with the native
// CLI). With MAGCAL_NATIVE_CLI set, the native binary also runs live.
import test from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { readFileSync, existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { calibrationToJSON } from '../src/index.node.js';
import { m } from './helpers/setup.js';
import { compareDocs } from './helpers/parity.js';

// The enforced bound: every number within 1e-12 of the native value,
// relative to max(|value|, the scale of its unit) (helpers/parity.js), and
// every string, integer and key equal, except joint_iterations (the last
// Levenberg-Marquardt step's acceptance is rounding's choice). What makes
// this hold: no Eigen SIMD in either build, -ffp-contract=off, refinements
// that stop on the gradient (Gauss-Newton polish), not on a flat cost.
const BOUND = 1e-12;
const TARGET = 1e-12;
const data = new URL('../../tests/data/', import.meta.url);
const manifest = JSON.parse(readFileSync(new URL('parity.json', data), 'utf8'));
const bin = fileURLToPath(new URL('../bin/magcal.js', import.meta.url));
const native = process.env.MAGCAL_NATIVE_CLI;
const path = (f) => fileURLToPath(new URL(f, data));

function jsCli(args) {
  const r = spawnSync(process.execPath, [bin, ...args], { encoding: 'utf8', maxBuffer: 1 << 26 });
  assert.equal(r.status, 0, r.stderr);
  return r.stdout;
}

test('the vectors exist and stay small', () => {
  assert.ok(manifest.cases.length >= 5);
  let total = 0;
  for (const c of manifest.cases) {
    assert.ok(existsSync(path(c.csv)) && existsSync(path(c.native)), c.name);
    total += readFileSync(path(c.native)).length;
  }
  for (const f of new Set(manifest.cases.map((c) => c.csv))) total += readFileSync(path(f)).length;
  assert.ok(total < 200 * 1024, `tests/data holds ${total} bytes`);
});

/** @type {Map<string, {js: any, nat: any, worst: number}>} */
const results = new Map();
for (const c of manifest.cases) {
  test(`JS CLI matches the stored native JSON: ${c.name}`, (t) => {
    const js = JSON.parse(jsCli(['calibrate', path(c.csv), ...c.args, '--json']));
    const nat = JSON.parse(readFileSync(path(c.native), 'utf8'));
    const r = compareDocs(js, nat);
    t.diagnostic(`largest scaled relative difference ${r.worst.toExponential(2)} at ${r.where}`);
    assert.deepEqual(r.mismatches, []);
    assert.ok(r.worst <= BOUND, `${r.worst} > ${BOUND} at ${r.where}`);
    results.set(c.name, { js, nat, worst: r.worst });
  });
}

test(`target: ${TARGET} relative on every case`, () => {
  for (const [name, { worst }] of results) {
    assert.ok(worst <= TARGET, `${name}: ${worst}`);
  }
});

test('the API path (parser -> m.groupByAzimuth -> calibrate) matches too', () => {
  const c = manifest.cases.find((x) => x.args.length === 0);
  const p = m.createStreamParser();
  const batches = [p.feed(readFileSync(path(c.csv))), p.finish()];
  const cal = m.calibrate(m.groupByAzimuth(batches), undefined, p.counts);
  const nat = JSON.parse(readFileSync(path(c.native), 'utf8'));
  const js = JSON.parse(calibrationToJSON(cal));
  assert.equal(JSON.stringify(js), JSON.stringify(JSON.parse(jsCli(['calibrate', path(c.csv), '--json']))), 'API and CLI agree exactly');
  const r = compareDocs(js, nat);
  assert.ok(r.worst <= BOUND, `${r.worst} at ${r.where}`);
});

test('live: the native CLI gives the same JSON', { skip: !native && 'MAGCAL_NATIVE_CLI not set' }, (t) => {
  const run = (args) => {
    const r = spawnSync(native, args, { encoding: 'utf8', maxBuffer: 1 << 26 });
    assert.equal(r.status, 0, r.stderr);
    return r.stdout;
  };
  let worst = 0;
  for (const c of manifest.cases) {
    const js = JSON.parse(jsCli(['calibrate', path(c.csv), ...c.args, '--json']));
    const nat = JSON.parse(run(['calibrate', path(c.csv), ...c.args, '--json']));
    const r = compareDocs(js, nat);
    assert.deepEqual(r.mismatches, [], c.name);
    assert.ok(r.worst <= BOUND, `${c.name}: ${r.worst} at ${r.where}`);
    worst = Math.max(worst, r.worst);
  }
  t.diagnostic(`largest scaled relative difference over all cases ${worst.toExponential(2)}`);
});

// The simulator takes its sin, cos and log from core/src/util/portable_math.hpp
// (no libm: glibc's and musl's differ in the last place), so a capture is
// the same bytes natively and in wasm, unquantised %.17g values included.
test('live: the native and the JS simulate write the same CSV, byte for byte', { skip: !native && 'MAGCAL_NATIVE_CLI not set' }, () => {
  const cases = [
    ['--seed', '21'],
    ['--seed', '22', '--noise', '3.5', '--quantisation', '0', '--azimuths', '0,33.3,200'],
    ['--seed', '23', '--noise', '0', '--quantisation', '0', '--azimuths', '0,33.3,200', '--samples', '50'],
    ['--seed', '24', '--drift', '40', '--turns', '3', '--outliers', '0.05', '--quantisation', '0', '--start-roll', '1e5'],
    ['--seed', '25', '--coverage', '137', '--saturation', '3000', '--non-orthogonality', '-7', '--soft-iron-angle', '-123.4'],
    ['--seed', '26', '--noise-correlation', '0.9', '--wobble', '3', '--pauses', '2', '--pause-fraction', '0.4', '--distortion', '1.5',
      '--temperature-drift', '-3', '--xy-skew', '0.4', '--samples', '60', '--turns', '2', '--quantisation', '0'],
    ['--seed', '27', '--wobble', '20', '--distortion', '10', '--coverage', '200', '--xy-skew', '1'],
  ];
  for (const args of cases) {
    const r = spawnSync(native, ['simulate', ...args], { encoding: 'utf8', maxBuffer: 1 << 26 });
    assert.equal(r.status, 0, r.stderr);
    const js = jsCli(['simulate', ...args]);
    if (js === r.stdout) continue;
    const a = js.split('\n'), b = r.stdout.split('\n');
    const i = a.findIndex((l, k) => l !== b[k]);
    assert.fail(`simulate ${args.join(' ')}: line ${i + 1} differs: ${a[i]} (JS) vs ${b[i]} (native)`);
  }
});
