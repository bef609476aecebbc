import test from 'node:test';
import assert from 'node:assert/strict';
import { createMagcal, STATUS_NAMES, MagcalError } from '../src/index.node.js';
import { m, sim, assertClose } from './helpers/setup.js';

test('createMagcal loads once and shares the instance', async () => {
  assert.equal(await createMagcal(), m);
  assert.equal(m.aborted, false);
});

test('status names match the core, in its numeric order', () => {
  assert.deepEqual([...m.statusNames], [...STATUS_NAMES]);
  assert.equal(new MagcalError('DEGENERATE', 'x') instanceof Error, true);
});

test('defaultOptions: default and document presets', () => {
  const d = m.defaultOptions();
  assert.equal(d.method, 'joint');
  assert.equal(d.fit, 'geometric');
  const doc = m.defaultOptions('document');
  assert.equal(doc.method, 'mse');
  assert.equal(doc.fit, 'lsq');
  assert.deepEqual(m.optionNames.fit, ['lsq', 'direct', 'taubin', 'geometric', 'lsq_origin']);
});

test('simulate is deterministic and gives the truth', () => {
  const a = m.simulate({ seed: 9, azimuthsDeg: [0, 120, 240], samplesPerTurn: 100 });
  const b = m.simulate({ seed: 9n, azimuthsDeg: new Float64Array([0, 120, 240]), samplesPerTurn: 100 });
  assert.equal(a.sets.length, 3);
  assert.equal(a.sets[1].azimuthDeg, 120);
  assert.equal(a.sets[0].x.length, 100);
  assert.deepEqual(a, b);
  assert.notDeepEqual(m.simulate({ seed: 10 }).sets[0].x, m.simulate({ seed: 11 }).sets[0].x);
  assert.deepEqual(a.truth.b, [1500, -900]);
  assert.ok(a.sets[0].t instanceof Float64Array && a.sets[0].trueRollDeg.length === 100);
});

test('fitEllipse: every method finds the simulated centre', () => {
  const set = sim.sets[2];
  for (const method of m.optionNames.fit) {
    const f = m.fitEllipse(set, { method });
    assert.ok(f.semiMajor >= f.semiMinor && f.semiMinor > 0, method);
    assert.equal(f.used, set.x.length);
    assert.ok(Math.abs(f.centre[0] - 1500) < 200 && Math.abs(f.centre[1] + 900) < 200, `${method}: ${f.centre}`);
  }
  const inter = new Float64Array(2 * set.x.length);
  set.x.forEach((x, i) => ((inter[2 * i] = x), (inter[2 * i + 1] = set.y[i])));
  assert.deepEqual(m.fitEllipse(inter, { method: 'taubin' }), m.fitEllipse({ x: Array.from(set.x), y: set.y }, { method: 'taubin' }));
});

test('calibrate: array-of-sets and interleaved forms agree; K and b near the truth', () => {
  const a = m.calibrate(sim.sets);
  const counts = sim.sets.map((s) => s.x.length);
  const xy = new Float64Array(2 * counts.reduce((p, c) => p + c, 0));
  let at = 0;
  for (const s of sim.sets) for (let i = 0; i < s.x.length; i++) ((xy[at++] = s.x[i]), (xy[at++] = s.y[i]));
  const b = m.calibrate({ xy, counts, azimuthsDeg: sim.sets.map((s) => s.azimuthDeg) });
  assert.deepEqual(a, b);
  assert.ok(Math.abs(a.b[0] - 1500) < 5 && Math.abs(a.b[1] + 900) < 5, `b = ${a.b}`);
  assert.equal(a.report.azimuths.length, 8);
  assert.equal(a.options.method, 'joint');
  assert.ok(!('computeUncertainty' in a.options), 'options hold exactly the schema fields');
  for (const method of ['mse', 'traditional', 'joint']) {
    const c = m.calibrate(sim.sets, { method, fit: 'direct' });
    assert.equal(c.options.method, method);
    assertClose(c.b, a.b, 1e-2);
  }
  const doc = m.calibrate(sim.sets, { preset: 'document' });
  assert.equal(doc.options.method, 'mse');
  assert.equal(m.calibrate(sim.sets, { preset: 'document', fit: 'taubin' }).options.fit, 'taubin');
});

test('apply: calibrated samples lie on a circle, roll follows the truth', () => {
  const cal = m.calibrate(sim.sets, { radius: 'unit' });
  const s = sim.sets[0];
  // With the heading, the azimuth-dependent offset is removed too.
  const r = m.apply(cal, s.x, s.y, { headingDeg: s.azimuthDeg });
  assert.ok(r.x instanceof Float64Array && r.rollDeg.length === s.x.length);
  // Each azimuth's circle has its own radius (the in-plane field changes with heading).
  const radii = Array.from(r.x, (x, i) => Math.hypot(x, r.y[i]));
  const mean = radii.reduce((p, q) => p + q, 0) / radii.length;
  assert.ok(mean > 0.5 && mean < 1.5, `mean radius ${mean}`);
  for (const q of radii) assert.ok(Math.abs(q / mean - 1) < 0.02, `radius ${q} vs ${mean}`);
  const noHeading = m.apply(cal, s.x, s.y);
  assert.equal(noHeading.rollDeg.length, s.x.length);
  // The calibrated roll differs from the true roll by a constant (the frame's rotation).
  const d = Array.from(r.rollDeg, (v, i) => ((v - s.trueRollDeg[i] + 540) % 360) - 180);
  const spread = Math.max(...d) - Math.min(...d);
  assert.ok(spread < 5, `roll error spread ${spread} deg`);
});

test('coverage and turnStarts detect turns', () => {
  const two = m.simulate({ seed: 2, azimuthsDeg: [0], turnsPerAzimuth: 3, samplesPerTurn: 120 }).sets[0];
  const f = m.fitEllipse(two);
  const c = m.coverage(two, f);
  assert.ok(c.coveredDeg > 350 && Math.abs(c.sweptDeg) > 3 * 350, JSON.stringify(c));
  const starts = m.turnStarts(two, f);
  assert.equal(starts[0], 0);
  assert.ok(starts.length >= 2 && starts.length <= 4, `starts ${starts}`);
  const half = m.simulate({ seed: 2, azimuthsDeg: [0], coverageDeg: 180 }).sets[0];
  assert.ok(m.coverage(half, m.fitEllipse(half, { method: 'taubin' })).coveredDeg < 200);
});

test('createLiveFit refits from moments as samples arrive', () => {
  const s = sim.sets[3];
  const live = m.createLiveFit();
  live.add({ x: s.x.subarray(0, 200), y: s.y.subarray(0, 200) });
  for (let i = 200; i < s.x.length; i++) live.addPoint(s.x[i], s.y[i]);
  assert.equal(live.count, s.x.length);
  assertClose(live.fit({ method: 'taubin' }).centre, m.fitEllipse(s, { method: 'taubin' }).centre, 1e-9);
  live.clear();
  assert.equal(live.count, 0);
  live.close();
  live.close();
});

test('outputs are owned copies that survive memory growth', () => {
  const r = m.apply({ K: [[1, 0], [0, 1]], b: [0, 0], azimuthOffset: null }, [1, 2], [3, 4]);
  const big = m.simulate({ seed: 1, azimuthsDeg: [0], samplesPerTurn: 2_000_000 });
  m.fitEllipse(big.sets[0], { method: 'lsq' });
  assert.deepEqual(Array.from(r.x), [1, 2]);
  assert.deepEqual(Array.from(r.y), [3, 4]);
});
