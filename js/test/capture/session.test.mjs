// CaptureSession: grouping, live coverage and turns, selection, editing,
// calibrate() and its errors, caps.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { CaptureSession, DEFAULT_AZIMUTHS } from '../../src/capture/index.js';
import { MagcalError } from '../../src/index.node.js';
import { m, sim, fill, bitsEqual } from './fixtures.js';

const ref = (sets) => m.calibrate(sets.map((s) => ({ azimuthDeg: s.azimuthDeg, x: s.x, y: s.y })));

test('groups samples per azimuth and calibrates exactly like calibrate() on the same sets', () => {
  const s = fill(new CaptureSession(m));
  assert.deepEqual(s.azimuthsDeg, [...DEFAULT_AZIMUTHS]);
  for (const set of sim.sets) {
    const got = s.samples(set.azimuthDeg);
    assert.ok(bitsEqual(got.x, set.x) && bitsEqual(got.y, set.y) && bitsEqual(got.t, set.t));
  }
  const cal = s.calibrate();
  const want = ref(sim.sets);
  assert.deepEqual(cal.K, want.K);
  assert.deepEqual(cal.b, want.b);
  assert.ok(s.calibrationCurrent);
  s.addSample(sim.sets[0].x[0], sim.sets[0].y[0]);
  assert.ok(!s.calibrationCurrent, 'a new sample makes the calibration stale');
  s.close();
});

test('emits coverage while a turn fills and one turn event when it completes', () => {
  const s = new CaptureSession(m, { coverageEvery: 10, coverageIntervalMs: 0 });
  const cover = [];
  const turns = [];
  s.addEventListener('coverage', (e) => cover.push(e.detail));
  s.addEventListener('turn', (e) => turns.push(e.detail));
  const set = sim.sets[2];
  s.setAzimuth(90);
  for (let i = 0; i < set.x.length; i++) s.addSample(set.x[i], set.y[i], set.t[i]);
  s.flushCoverage();
  assert.ok(cover.length >= 30, `${cover.length} coverage events`);
  const last = cover.at(-1);
  assert.equal(last.azimuthDeg, 90);
  assert.equal(last.samples, 360);
  assert.equal(last.turns, 1);
  assert.ok(last.coveredDeg > 350 && last.largestGapDeg < 10, JSON.stringify(last));
  const half = cover.find((c) => c.samples >= 180);
  assert.ok(half.coveredDeg > 150 && half.coveredDeg < 210 && half.turns === 0, JSON.stringify(half));
  assert.deepEqual(turns, [{ azimuthDeg: 90, turns: 1 }]);
  s.close();
});

test('calibrate() names the azimuths without a complete turn', () => {
  const s = fill(new CaptureSession(m), sim.sets.slice(0, 6));
  s.setAzimuth(270);
  const part = sim.sets[6];
  s.addSamples({ x: part.x.subarray(0, 100), y: part.y.subarray(0, 100) });
  assert.deepEqual(s.missingAzimuths(), [270, 315]);
  assert.throws(() => s.calibrate(), (e) => e instanceof MagcalError && e.code === 'INSUFFICIENT_COVERAGE'
    && /azimuths 270° \(100 samples, \d+° covered\), 315° \(0 samples/.test(e.message) && e.details.missingAzimuths.length === 2);
  s.close();
});

test('one turn or all turns per azimuth', () => {
  const multi = m.simulate({ seed: 4, turnsPerAzimuth: 3, azimuthsDeg: [0, 90, 180, 270] });
  const s = new CaptureSession(m, { azimuthsDeg: [0, 90, 180, 270], turnSelection: 'one' });
  fill(s, multi.sets);
  const cov = s.coverage();
  for (const c of cov) assert.equal(c.turns, 3);
  const one = s.selectedSets();
  for (let i = 0; i < 4; i++) {
    const t = multi.sets[i].turns[0];
    assert.ok(Math.abs(one[i].x.length - t.count) <= 3, `turn 0 holds ${one[i].x.length} samples, sim says ${t.count}`);
    assert.ok(bitsEqual(one[i].x, multi.sets[i].x.subarray(0, one[i].x.length)));
  }
  s.selectTurns(90, 'all');
  s.selectTurns(180, 2);
  const sets = s.selectedSets();
  assert.equal(sets[1].x.length, multi.sets[1].x.length);
  assert.ok(bitsEqual(sets[2].x, multi.sets[2].x.subarray(multi.sets[2].x.length - sets[2].x.length)));
  s.selectTurns(0, 5);
  assert.deepEqual(s.missingAzimuths(), [0], 'a turn that does not exist is missing');
  assert.throws(() => s.selectTurns(0, -1), /selection/);
  s.close();
});

test('discard, redo, append and any azimuth list', () => {
  const s = new CaptureSession(m, { azimuthsDeg: [10, 130, 250] });
  assert.equal(s.currentAzimuthDeg, 10);
  const a = sim.sets[0];
  s.addSamples({ x: a.x, y: a.y });
  assert.equal(s.nextAzimuth(), 130);
  assert.equal(s.nextAzimuth(), 250);
  assert.equal(s.nextAzimuth(), 10);
  assert.equal(s.previousAzimuth(), 250);
  s.append(10);
  s.addSamples({ x: a.x.subarray(0, 5), y: a.y.subarray(0, 5) });
  assert.equal(s.samples(10).x.length, 365);
  assert.equal(s.redo(10), 10);
  assert.equal(s.samples(10).x.length, 0);
  s.setAzimuth(33);
  assert.deepEqual(s.azimuthsDeg, [10, 130, 250, 33]);
  s.removeAzimuth(33);
  assert.deepEqual(s.azimuthsDeg, [10, 130, 250]);
  s.addSamples({ x: [1, 2], y: [3, 4], azimuthDeg: [130, NaN] });
  assert.equal(s.samples(130).x.length, 1, 'a stream azimuth wins over the current one');
  assert.throws(() => s.discard(77), /not in this session/);
  assert.throws(() => new CaptureSession(m, { azimuthsDeg: [0, 0] }), /duplicates/);
  assert.throws(() => new CaptureSession(m, { bogus: 1 }), /unknown session option 'bogus'/);
  assert.throws(() => s.addSamples({ x: [NaN], y: [1] }), (e) => e.code === 'NON_FINITE');
  s.close();
});

test('caps: samples per azimuth and in total, with clear errors', () => {
  const s = new CaptureSession(m, { maxSamplesPerAzimuth: 100, maxTotalSamples: 150 });
  const a = sim.sets[0];
  assert.throws(() => s.addSamples({ x: a.x.subarray(0, 120), y: a.y.subarray(0, 120) }),
    (e) => e.code === 'LIMIT_EXCEEDED' && e.details.accepted === 100 && e.details.rejected === 20 && /maxSamplesPerAzimuth/.test(e.message));
  s.nextAzimuth();
  assert.throws(() => s.addSamples({ x: a.x.subarray(0, 80), y: a.y.subarray(0, 80) }),
    (e) => e.code === 'LIMIT_EXCEEDED' && e.details.accepted === 50 && /maxTotalSamples/.test(e.message));
  assert.equal(s.totalSamples, 150);
  s.discard(0);
  assert.equal(s.addSamples({ x: a.x.subarray(0, 10), y: a.y.subarray(0, 10) }), 10);
  s.close();
});
