// The bad-input table, JS side: every row gives a specific code and a
// message that says where, and the instance stays usable afterwards.
import test from 'node:test';
import assert from 'node:assert/strict';
import { MagcalError } from '../src/index.node.js';
import { m, sim, throwsCode } from './helpers/setup.js';

const good = sim.sets;
const set = (over) => good.map((s, i) => (i === 2 ? { ...s, ...over } : s));

test('wrong types from JS give INVALID_ARGUMENT naming the field', () => {
  throwsCode(() => m.calibrate('sets'), 'INVALID_ARGUMENT', /sets must be/);
  throwsCode(() => m.calibrate(set({ x: 'abc' })), 'INVALID_ARGUMENT', /sets\[2\]\.x must be a Float64Array/);
  throwsCode(() => m.calibrate(set({ x: [1, '2', 3, 4, 5], y: [1, 2, 3, 4, 5] })), 'INVALID_ARGUMENT', /sets\[2\]\.x\[1\] must be a number, got string/);
  throwsCode(() => m.calibrate(set({ x: [1, {}, 3], y: [1, 2, 3] })), 'INVALID_ARGUMENT', /sets\[2\]\.x\[1\].*object/);
  // eslint-disable-next-line no-sparse-arrays
  throwsCode(() => m.calibrate(set({ x: [1, , 3], y: [1, 2, 3] })), 'INVALID_ARGUMENT', /sets\[2\]\.x\[1\] is missing \(sparse array\)/);
  throwsCode(() => m.calibrate(set({ azimuthDeg: '45' })), 'INVALID_ARGUMENT', /sets\[2\]\.azimuthDeg/);
  throwsCode(() => m.calibrate([null]), 'INVALID_ARGUMENT', /sets\[0\]/);
  throwsCode(() => m.calibrate(good, { methd: 'mse' }), 'INVALID_ARGUMENT', /unknown option 'methd'/);
  throwsCode(() => m.calibrate(good, { method: 'best' }), 'INVALID_ARGUMENT', /^options\.method: unknown value 'best' \(mse, traditional, joint\)$/);
  throwsCode(() => m.calibrate(good, { outlierSigma: '5' }), 'INVALID_ARGUMENT', /options\.outlierSigma must be a number/);
  throwsCode(() => m.calibrate(good, { rejectOutliers: 1 }), 'INVALID_ARGUMENT', /rejectOutliers/);
  throwsCode(() => m.fitEllipse(new BigInt64Array(10)), 'INVALID_ARGUMENT', /BigInt/);
  throwsCode(() => m.apply({ K: [[1, 0]], b: [0, 0] }, [1], [1]), 'INVALID_ARGUMENT', /calibration\.K/);
  throwsCode(() => m.apply({ K: [[1, 0], [0, 'x']], b: [0, 0] }, [1], [1]), 'INVALID_ARGUMENT', /calibration\.K\[1\]\[1\]/);
  throwsCode(() => m.simulate({ seed: -1 }), 'INVALID_ARGUMENT', /seed/);
  throwsCode(() => m.simulate({ seed: 1.5 }), 'INVALID_ARGUMENT', /seed/);
  throwsCode(() => m.createStreamParser({ delimiter: ',,' }), 'INVALID_ARGUMENT', /delimiter/);
  throwsCode(() => m.createStreamParser({ x: -1 }), 'INVALID_ARGUMENT', /options\.x/);
});

test('mismatched lengths give SIZE_MISMATCH', () => {
  throwsCode(() => m.calibrate(set({ x: good[2].x.subarray(1) })), 'SIZE_MISMATCH', /sets\[2\]: x has 359 values, y has 360/);
  throwsCode(() => m.calibrate({ xy: [1, 2, 3], counts: [1], azimuthsDeg: [0] }), 'SIZE_MISMATCH', /even length/);
  throwsCode(() => m.calibrate({ xy: new Float64Array(20), counts: [4, 4], azimuthsDeg: [0, 1] }), 'SIZE_MISMATCH', /add up to 8 samples, sets\.xy holds 10/);
  throwsCode(() => m.calibrate({ xy: new Float64Array(20), counts: [10], azimuthsDeg: [0, 1] }), 'SIZE_MISMATCH', /azimuthsDeg/);
  throwsCode(() => m.apply({ K: [[1, 0], [0, 1]], b: [0, 0] }, [1, 2], [1]), 'SIZE_MISMATCH');
});

test('core errors come back with their codes and name the set', () => {
  throwsCode(() => m.calibrate([]), 'TOO_FEW_SAMPLES');
  throwsCode(() => m.calibrate(set({ x: good[2].x.subarray(0, 3), y: good[2].y.subarray(0, 3) })), 'TOO_FEW_SAMPLES', /set 2|azimuth 90/);
  const nan = Float64Array.from(good[2].x);
  nan[17] = NaN;
  throwsCode(() => m.calibrate(set({ x: nan })), 'NON_FINITE', /17/);
  const inf = Float64Array.from(good[2].y);
  inf[3] = -Infinity;
  throwsCode(() => m.fitEllipse({ x: good[2].x, y: inf }), 'NON_FINITE', /3/);
  throwsCode(() => m.fitEllipse({ x: new Float64Array(50).fill(7), y: new Float64Array(50).fill(7) }), 'DEGENERATE');
  const line = Float64Array.from({ length: 50 }, (_, i) => i);
  throwsCode(() => m.fitEllipse({ x: line, y: line.map((v) => 2 * v + 1) }), 'DEGENERATE');
  throwsCode(() => m.fitEllipse([1, 2, 3, 4]), 'TOO_FEW_SAMPLES');
  throwsCode(() => m.calibrate(good, { outlierSigma: -1 }), 'INVALID_ARGUMENT', /outlier_sigma|outlierSigma/);
  throwsCode(() => m.calibrate(good, { maxIterations: 0 }), 'INVALID_ARGUMENT', /max_iterations|maxIterations/);
  throwsCode(() => m.simulate({ samplesPerTurn: 2 }), 'INVALID_ARGUMENT');
  const arc = m.simulate({ seed: 3, coverageDeg: 30 }).sets;
  throwsCode(() => m.calibrate(arc), 'INSUFFICIENT_COVERAGE', /set|azimuth/);
});

test('a hyperbola-shaped set is NOT_ELLIPSE (or degenerate), never a calibration', () => {
  const t = Float64Array.from({ length: 60 }, (_, i) => -3 + i / 10);
  const x = Float64Array.from([...t, ...t].map((v) => Math.cosh(v) * 100));
  const y = Float64Array.from([...t, ...t].map((v, i) => Math.sinh(v) * 100 * (i < 60 ? 1 : -1)));
  let err;
  try {
    m.fitEllipse({ x, y }, { method: 'lsq' });
  } catch (e) {
    err = e;
  }
  assert.ok(err instanceof MagcalError && ['NOT_ELLIPSE', 'DEGENERATE'].includes(err.code), String(err));
});

test('huge inputs are refused before they can exhaust the capped wasm heap', () => {
  throwsCode(() => m.calibrate({ xy: { length: 0 }, counts: [], azimuthsDeg: [] }), 'INVALID_ARGUMENT');
  throwsCode(() => m.simulate({ azimuthsDeg: [0, 1, 2, 3], samplesPerTurn: 10_000_000, turnsPerAzimuth: 1 }), 'LIMIT_EXCEEDED');
});

test('the instance is still usable after every error above', () => {
  assert.equal(m.aborted, false);
  assert.equal(m.calibrate(good).report.azimuths.length, 8);
});
