// The run-time re-centring tracker: API, errors, and the CLI's apply --track
// against the native CLI (live, when MAGCAL_NATIVE_CLI is set).
import test from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { MagcalError, calibrationToJSON } from '../src/index.node.js';
import { m } from './helpers/setup.js';

const cal = m.calibrate(m.simulate({ seed: 5 }).sets);
const drifting = m.simulate({ seed: 99, azimuthsDeg: [30], turnsPerAzimuth: 12, driftPerTurn: 40 }).sets[0];

/** Roll RMS in degrees after removing one constant rotation, from sample `skip`. */
function rollRms(roll, truth, skip) {
  const d = [];
  for (let i = skip; i < roll.length; i++) d.push((((roll[i] - truth[i]) % 360) + 540) % 360 - 180);
  const off = Math.atan2(d.reduce((a, v) => a + Math.sin((v * Math.PI) / 180), 0), d.reduce((a, v) => a + Math.cos((v * Math.PI) / 180), 0)) * (180 / Math.PI);
  return Math.sqrt(d.reduce((a, v) => a + ((((v - off) % 360) + 540) % 360 - 180) ** 2, 0) / d.length);
}

test('defaultTrackerOptions mirrors the core', () => {
  assert.deepEqual(m.defaultTrackerOptions(), {
    maxWindow: 4096, refitSweepDeg: 45, minArcDeg: 200, smoothing: 1, windowDeg: 270, predictDrift: true,
    method: 'kalman', driftPerTurn: 0.01, noise: 0, gateSigma: 5, smoothLagDeg: 0, smoothMaxSamples: 4096,
  });
});

test('the tracker follows drift that the fixed calibration does not', () => {
  const t = m.createTracker(cal);
  const n = drifting.x.length, skip = Math.floor(n / 12);
  const third = Math.floor(n / 3);
  const a = t.push(drifting.x.subarray(0, third), drifting.y.subarray(0, third));
  const b = t.push(drifting.x.subarray(third), drifting.y.subarray(third));
  assert.ok(a instanceof Float64Array && a.length + b.length === n);
  const roll = new Float64Array(n);
  roll.set(a);
  roll.set(b, third);
  const fixed = m.apply(cal, drifting.x, drifting.y).rollDeg;
  const rt = rollRms(roll, drifting.trueRollDeg, skip), rf = rollRms(fixed, drifting.trueRollDeg, skip);
  assert.ok(rt < rf, `tracker ${rt} deg, fixed ${rf} deg`);
  assert.ok(t.refits >= 12 * 8 - 16, `${t.refits} refits`);
  const off = t.offset;
  assert.ok(Array.isArray(off) && off.length === 2 && off.every(Number.isFinite));
  // One sample at a time gives the same angles as batches; reset() forgets.
  t.reset();
  assert.equal(t.refits, 0);
  assert.deepEqual(t.offset, [0, 0]);
  for (let i = 0; i < 500; i++) assert.equal(t.push(drifting.x[i], drifting.y[i])[0], roll[i]);
  assert.ok(Number.isNaN(t.push(NaN, 1)[0]));
  t.close();
  t.close();
  assert.throws(() => t.push(1, 2), /closed/);
});

test('both tracker methods follow drift; the default filter more closely', () => {
  const n = drifting.x.length, skip = Math.floor(n / 12);
  const fixed = rollRms(m.apply(cal, drifting.x, drifting.y).rollDeg, drifting.trueRollDeg, skip);
  const run = (options) => {
    const t = m.createTracker(cal, options);
    const r = rollRms(t.push(drifting.x, drifting.y), drifting.trueRollDeg, skip);
    t.close();
    return r;
  };
  const kalman = run(), window = run({ method: 'window' });
  assert.ok(kalman < window && window < fixed, `kalman ${kalman} deg, window ${window} deg, fixed ${fixed} deg`);
});

test('the smoother refines every roll once, in order, closer to the truth than the causal roll', () => {
  const d = m.simulate({ seed: 12, azimuthsDeg: [30], turnsPerAzimuth: 12, driftPerTurn: 20, noise: 1, axialCoupling: [0, 0] }).sets[0];
  const truthCal = m.calibrate(m.simulate({ seed: 12, noise: 1, axialCoupling: [0, 0] }).sets);
  const n = d.x.length, skip = Math.floor(n / 12);
  const x = Float64Array.from(d.x);
  x[400] = NaN;
  const t = m.createTracker(truthCal, { smoothLagDeg: 180 });
  const causal = [], smooth = [];
  for (let i = 0; i < n; i += 250) {
    causal.push(...t.push(x.subarray(i, i + 250), d.y.subarray(i, i + 250)));
    smooth.push(...t.smoothed());
  }
  assert.ok(smooth.length < n, 'the last half turn waits for finish()');
  smooth.push(...t.finish());
  assert.equal(smooth.length, n);
  assert.equal(t.smoothed().length, 0);
  assert.ok(Number.isNaN(smooth[400]) && Number.isNaN(causal[400]));
  // The causal rolls do not change with smoothing on.
  const plain = m.createTracker(truthCal);
  assert.deepEqual([...plain.push(x, d.y)].slice(0, 1000).map(String), causal.slice(0, 1000).map(String));
  plain.close();
  smooth[400] = causal[400] = d.trueRollDeg[400];
  const rc = rollRms(causal, d.trueRollDeg, skip), rs = rollRms(smooth, d.trueRollDeg, skip);
  assert.ok(rs < 0.8 * rc, `smoothed ${rs} deg, causal ${rc} deg`);
  t.close();
  const off = m.createTracker(truthCal);
  off.push(d.x, d.y);
  assert.equal(off.finish().length, 0);
  off.close();
});

test('createTracker checks its inputs', () => {
  assert.throws(() => m.createTracker(cal, { smoothLagDeg: 4000 }), /options\.smoothLagDeg: must be \[0, 3600\], got 4000/);
  assert.throws(() => m.createTracker(cal, { smoothLagDeg: 90, method: 'window' }), /options\.smoothLagDeg > 0 needs method kalman/);
  assert.throws(() => m.createTracker(cal, { smoothMaxSamples: 1.5 }), /smoothMaxSamples/);
  assert.throws(() => m.createTracker(null), MagcalError);
  assert.throws(() => m.createTracker({ K: [[1, 0]], b: [0, 0] }), /calibration\.K/);
  assert.throws(() => m.createTracker(cal, { windowSize: 3 }), /unknown option 'windowSize'/);
  assert.throws(() => m.createTracker(cal, { maxWindow: 2.5 }), /maxWindow/);
  assert.throws(() => m.createTracker(cal, { predictDrift: 1 }), /predictDrift/);
  assert.throws(() => m.createTracker(cal, { method: 'median' }), (e) => e instanceof MagcalError && /options\.method/.test(e.message));
  assert.throws(() => m.createTracker(cal, { gateSigma: NaN }), /gateSigma/);
  // Out of range: refused with the core's range, as in every layer (never replaced by a default).
  assert.throws(() => m.createTracker(cal, { maxWindow: 4 }), /options\.maxWindow: must be \[16, 16777216\], got 4/);
  assert.throws(() => m.createTracker(cal, { smoothing: 7 }), /options\.smoothing: must be \(0, 1\], got 7/);
  assert.throws(() => m.createTracker(cal, { minArcDeg: 300 }), /options\.minArcDeg: must be at most window_deg/);
  const t = m.createTracker(cal, { maxWindow: 64, smoothing: 0.5 });
  assert.throws(() => t.push([1, 2], [1]), (e) => e instanceof MagcalError && e.code === 'SIZE_MISMATCH');
  t.close();
});

const bin = fileURLToPath(new URL('../bin/magcal.js', import.meta.url));
const native = process.env.MAGCAL_NATIVE_CLI;

test('apply --track: JS CLI output, and the native CLI byte for byte when available', (t) => {
  const dir = mkdtempSync(join(tmpdir(), 'magcal-track-'));
  const calPath = join(dir, 'cal.json'), csv = join(dir, 'in.csv');
  writeFileSync(calPath, calibrationToJSON(cal));
  const s = m.simulate({ seed: 4, azimuthsDeg: [0, 90], turnsPerAzimuth: 4, driftPerTurn: 30 }).sets;
  let text = 'azimuth_deg,x,y\n';
  for (const set of s) for (let i = 0; i < set.x.length; i++) text += `${set.azimuthDeg},${set.x[i]},${set.y[i]}\n`;
  writeFileSync(csv, text);
  const args = ['apply', '--track', '--calibration', calPath, csv];
  const js = spawnSync(process.execPath, [bin, ...args], { encoding: 'utf8', maxBuffer: 1 << 26 });
  assert.equal(js.status, 0, js.stderr);
  const lines = js.stdout.trim().split('\n');
  assert.equal(lines[0], 'x,y,roll_deg');
  assert.equal(lines.length - 1, s[0].x.length + s[1].x.length);
  const bad = spawnSync(process.execPath, [bin, 'apply', '--track', '--heading', '3', '--calibration', calPath, csv], { encoding: 'utf8' });
  assert.equal(bad.status, 2);
  assert.match(bad.stderr, /--heading cannot be combined with --track/);
  const win = [...args, '--track-method', 'window'];
  const jsw = spawnSync(process.execPath, [bin, ...win], { encoding: 'utf8', maxBuffer: 1 << 26 });
  assert.equal(jsw.status, 0, jsw.stderr);
  assert.notEqual(jsw.stdout, js.stdout);
  const badm = spawnSync(process.execPath, [bin, ...args, '--track-method', 'median'], { encoding: 'utf8' });
  assert.equal(badm.status, 2);
  assert.match(badm.stderr, /--track-method: 'median' is not kalman or window/);
  const lagged = [...args, '--track-lag', '180'];
  const jsl = spawnSync(process.execPath, [bin, ...lagged], { encoding: 'utf8', maxBuffer: 1 << 26 });
  assert.equal(jsl.status, 0, jsl.stderr);
  assert.equal(jsl.stdout.split('\n').length, js.stdout.split('\n').length);
  assert.notEqual(jsl.stdout, js.stdout);
  // The same x,y columns: only the roll is refined.
  const cols = (text) => text.split('\n').map((l) => l.split(',').slice(0, 2).join(','));
  assert.deepEqual(cols(jsl.stdout), cols(js.stdout));
  const badl = spawnSync(process.execPath, [bin, ...win, '--track-lag', '90'], { encoding: 'utf8' });
  assert.equal(badl.status, 2);
  assert.match(badl.stderr, /--track-lag needs --track-method kalman/);
  if (!native) return t.diagnostic('MAGCAL_NATIVE_CLI not set: native comparison skipped');
  const natl = spawnSync(native, [...win, '--track-lag', '90'], { encoding: 'utf8' });
  assert.equal(natl.status, 2);
  assert.match(natl.stderr, /--track-lag needs --track-method kalman/);
  for (const [a, out] of [[args, js.stdout], [win, jsw.stdout], [lagged, jsl.stdout]]) {
    const nat = spawnSync(native, a, { encoding: 'utf8', maxBuffer: 1 << 26 });
    assert.equal(nat.status, 0, nat.stderr);
    assert.equal(out, nat.stdout);
  }
  const natm = spawnSync(native, [...args, '--track-method', 'median'], { encoding: 'utf8' });
  assert.equal(natm.status, 2);
  assert.match(natm.stderr, /--track-method: 'median' is not kalman or window/);
});
