// magcal verify and m.verify() (the core's, through the wasm): a simulated
// rig with an encoder column. The reported RMS is checked against the
// simulated error computed another way (the wasm apply() against the
// simulator's true roll, or the injected deviation's analytic RMS), the
// deviation coefficients recover a harmonic deviation added to the encoder,
// a lagging encoder's lag is recovered, and the native CLI (MAGCAL_NATIVE_CLI)
// prints the same text and the same JSON numbers (1e-12 relative).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { readFileSync } from 'node:fs';
import { calibrationToJSON, calibrationFromJSON } from '../src/index.node.js';
import { wrapDeg } from '../src/verify.js';
import { m, assertClose } from './helpers/setup.js';
import { bin } from './helpers/cli.js';

const dir = mkdtempSync(join(tmpdir(), 'magcal-verify-'));
const run = (args) => spawnSync(process.execPath, [bin, ...args], { encoding: 'utf8' });
const native = process.env.MAGCAL_NATIVE_CLI;
const verify = (...a) => m.verify(...a);
const RAD = Math.PI / 180;
const within = (got, want, rel, what) => assert.ok(Math.abs(got - want) <= rel * Math.abs(want), `${what}: ${got} vs ${want} (${((100 * (got - want)) / want).toFixed(2)}%)`);

/** A rig log azimuth_deg,x,y,encoder with encoder(set, i) degrees (4 decimals, as an encoder would print). */
function rigCsv(sim, encoder) {
  const lines = ['azimuth_deg,x,y,encoder'];
  sim.sets.forEach((s, k) => {
    for (let i = 0; i < s.x.length; i++) lines.push(`${s.azimuthDeg},${s.x[i]},${s.y[i]},${encoder(s, i, k).toFixed(4)}`);
  });
  return lines.join('\n') + '\n';
}

/** RMS of the true roll error after removing its circular mean, from the wasm apply() and atan2 wrapping. */
function simulatedError(cal, sim, perAzimuth = false) {
  const errs = sim.sets.map((s) => {
    const r = m.apply(cal, s.x, s.y, { headingDeg: s.azimuthDeg }).rollDeg;
    return Array.from(r, (v, i) => Math.atan2(Math.sin((v - s.trueRollDeg[i]) * RAD), Math.cos((v - s.trueRollDeg[i]) * RAD)) / RAD);
  });
  const all = errs.flat();
  const mean = Math.atan2(all.reduce((a, e) => a + Math.sin(e * RAD), 0), all.reduce((a, e) => a + Math.cos(e * RAD), 0)) / RAD;
  const rms = (v) => Math.sqrt(v.reduce((a, e) => a + (e - mean) ** 2, 0) / v.length);
  return { mean, rms: rms(all), perAzimuth: perAzimuth ? errs.map(rms) : null };
}

test('magcal verify on a simulated rig with an encoder: RMS, max and mean offset match the simulated roll error', () => {
  const sim = m.simulate({ seed: 41 });
  const cal = m.calibrate(sim.sets);
  const calPath = join(dir, 'cal.json'), csv = join(dir, 'rig.csv');
  writeFileSync(calPath, calibrationToJSON(cal));
  writeFileSync(csv, rigCsv(sim, (s, i) => s.trueRollDeg[i]));
  const r = run(['verify', '--calibration', calPath, csv, '--reference', 'encoder', '--json']);
  assert.equal(r.status, 0, r.stderr);
  const doc = JSON.parse(r.stdout);
  assert.equal(doc.schema, 'magcal.verification');
  assert.equal(doc.samples, 8 * 360);
  const want = simulatedError(cal, sim, true);
  // The calibrated roll's error is about 0.1 deg; the constant is the frame
  // rotation of the symmetric K against the simulator's S^-1.
  assert.ok(want.rms > 0.03 && want.rms < 0.3, `simulated error ${want.rms}`);
  within(doc.overall.rmsDeg, want.rms, 0.05, 'overall RMS');
  assert.ok(Math.abs(doc.overall.meanDeg - want.mean) < 0.01, `mean offset ${doc.overall.meanDeg} vs ${want.mean}`);
  assert.deepEqual(doc.azimuths.map((a) => a.azimuthDeg), sim.sets.map((s) => s.azimuthDeg));
  doc.azimuths.forEach((a, k) => within(a.rmsDeg, want.perAzimuth[k], 0.05, `RMS at ${a.azimuthDeg}`));
  assert.ok(doc.overall.maxDeg > doc.overall.rmsDeg * 2 && doc.overall.maxDeg < doc.overall.rmsDeg * 6, `max ${doc.overall.maxDeg}`);
  assert.equal(doc.card.length, 12);
  assert.equal(doc.card.reduce((n, c) => n + c.count, 0), 8 * 360);
  assert.deepEqual(doc.card.map((c) => c.fromDeg), [0, 30, 60, 90, 120, 150, 180, 210, 240, 270, 300, 330]);
  // No harmonic deviation left in a good calibration.
  for (const k of ['B', 'C', 'D', 'E']) assert.ok(Math.abs(doc.coefficients[k]) < 0.03, `${k} = ${doc.coefficients[k]}`);
  within(doc.coefficients.A, want.mean, 0.01, 'A');
  // The text report says the same.
  const t = run(['verify', '--calibration', calPath, csv, '--reference', 'encoder']);
  assert.equal(t.status, 0, t.stderr);
  assert.match(t.stdout, new RegExp(` overall +2880 +${doc.overall.meanDeg.toFixed(4)} +${doc.overall.rmsDeg.toFixed(4)} +${doc.overall.maxDeg.toFixed(4)}`));
  assert.match(t.stdout, /deviation card: error by calibrated roll, 12 bins of 30.0 deg/);
});

test('verify recovers a harmonic deviation added to the encoder (A + B sin + C cos + D sin 2 + E cos 2) and its RMS', () => {
  // Uniform roll rate so the deviation's RMS over the samples is the analytic one.
  const sim = m.simulate({ seed: 43, rollRateVariation: 0 });
  const t = sim.truth;
  // The true calibration: the calibrated roll is the true roll plus noise only.
  const truthCal = { K: t.K, b: t.b, azimuthOffset: { m: t.m, n: t.n } };
  const dev = { A: 0.5, B: 1.0, C: -0.6, D: 0.3, E: 0.2 };
  const f = (deg) => dev.A + dev.B * Math.sin(deg * RAD) + dev.C * Math.cos(deg * RAD) + dev.D * Math.sin(2 * deg * RAD) + dev.E * Math.cos(2 * deg * RAD);
  // The sensor reads the true roll; the reference lags it by f: error = f(roll).
  // The encoder is unwrapped across azimuths (k turns added): wrapping must not care.
  const enc = (s, i, k) => s.trueRollDeg[i] - f(s.trueRollDeg[i]) + 360 * k;
  const calPath = join(dir, 'truth.json'), csv = join(dir, 'rig-dev.csv');
  writeFileSync(calPath, calibrationToJSON(truthCal));
  writeFileSync(csv, rigCsv(sim, enc));
  const noise = simulatedError(truthCal, sim).rms;
  assert.ok(noise > 0.05 && noise < 0.2, `roll noise of the true calibration ${noise}`);
  const r = run(['verify', '--calibration', calPath, csv, '--reference', 'encoder', '--json']);
  assert.equal(r.status, 0, r.stderr);
  const doc = JSON.parse(r.stdout);
  for (const [k, v] of Object.entries(dev)) assert.ok(Math.abs(doc.coefficients[k] - v) < 0.02, `${k}: ${doc.coefficients[k]} vs ${v}`);
  const harmonic2 = (dev.B ** 2 + dev.C ** 2 + dev.D ** 2 + dev.E ** 2) / 2;
  within(doc.overall.rmsDeg, Math.sqrt(harmonic2 + noise ** 2), 0.05, 'RMS (overall mean removed)');
  within(doc.overall.meanDeg, dev.A, 0.05, 'mean offset');
  within(doc.residualRmsDeg, noise, 0.1, 'residual after the fitted deviation');
  // Without a zero the constant counts too.
  const none = JSON.parse(run(['verify', '--calibration', calPath, csv, '--reference', 'encoder', '--zero', 'none', '--json']).stdout);
  within(none.overall.rmsDeg, Math.sqrt(dev.A ** 2 + harmonic2 + noise ** 2), 0.05, 'RMS (no zero)');
  // The card's bin means follow the deviation at the bin centres (within the bin's spread of f).
  for (const c of doc.card) {
    const mid = (c.fromDeg + c.toDeg) / 2;
    assert.ok(Math.abs(c.meanDeg - f(mid)) < 0.1, `card ${c.fromDeg}-${c.toDeg}: ${c.meanDeg} vs f(${mid}) = ${f(mid)}`);
  }
});

test('verify(): a reference re-zeroed per azimuth (--zero azimuth), a reversed one (referenceScale -1), checks', () => {
  const sim = m.simulate({ seed: 47 });
  const cal = m.calibrate(sim.sets);
  const flat = (fn) => Float64Array.from(sim.sets.flatMap((s, k) => Array.from(s.x, (_, i) => fn(s, i, k))));
  const samples = { x: flat((s, i) => s.x[i]), y: flat((s, i) => s.y[i]), azimuthDeg: flat((s) => s.azimuthDeg) };
  const base = verify(cal, samples, flat((s, i) => s.trueRollDeg[i]));
  // A gyro integrated from zero at each azimuth: its zero differs per azimuth.
  const gyro = verify(cal, samples, flat((s, i, k) => s.trueRollDeg[i] - 17 * k - 3), { zero: 'azimuth' });
  base.azimuths.forEach((a, k) => assert.ok(Math.abs(wrapDeg(gyro.azimuths[k].meanDeg - a.meanDeg - 17 * k - 3)) < 1e-9, `offset at ${a.azimuthDeg}`));
  const perAz = verify(cal, samples, flat((s, i) => s.trueRollDeg[i]), { zero: 'azimuth' });
  assert.ok(Math.abs(gyro.overall.rmsDeg - perAz.overall.rmsDeg) < 1e-9);
  assert.ok(perAz.overall.rmsDeg <= base.overall.rmsDeg + 1e-12, 'per-azimuth zeros remove at least as much');
  // With the overall zero the per-azimuth offsets would count as error.
  assert.ok(verify(cal, samples, flat((s, i, k) => s.trueRollDeg[i] - 17 * k)).overall.rmsDeg > 10);
  // An encoder counting the other way, in counts of 4096 a turn.
  const counts = flat((s, i) => (-s.trueRollDeg[i] * 4096) / 360);
  const rev = verify(cal, samples, counts, { referenceScale: -360 / 4096 });
  assert.ok(Math.abs(rev.overall.rmsDeg - base.overall.rmsDeg) < 1e-9);
  // The per-sample outputs.
  assert.equal(base.errorDeg.length, samples.x.length);
  assert.ok(Math.abs(base.rollDeg[5] - m.apply(cal, [samples.x[5]], [samples.y[5]], { headingDeg: samples.azimuthDeg[5] }).rollDeg[0]) < 1e-9);
  // Wrapping to (-180, 180].
  assert.deepEqual([180, -180, 540, -190, 190, 0, 359.5, -0.5].map(wrapDeg), [180, 180, 180, 170, -170, 0, -0.5, -0.5]);
  assert.throws(() => verify(cal, samples, [1, 2]), /same length/);
  assert.throws(() => verify(cal, samples, counts, { zero: 'mean' }), /options.zero must be/);
  assert.throws(() => verify({ K: [[1, 0]], b: [0, 0] }, samples, counts), /calibration\.K/);
});

test('magcal verify: errors', () => {
  const csv = join(dir, 'small.csv');
  writeFileSync(csv, 'x,y,enc\n1,2,3\n');
  const cal = join(dir, 'id.json');
  writeFileSync(cal, calibrationToJSON({ K: [[1, 0], [0, 1]], b: [0, 0] }));
  let r = run(['verify', '--calibration', cal, csv]);
  assert.equal(r.status, 2);
  assert.match(r.stderr, /--reference COL is required/);
  // A column the options chose that the input lacks: named, a usage error (2) as for --x by name or index.
  r = run(['verify', '--calibration', cal, csv, '--reference', 'encoder']);
  assert.equal(r.status, 2);
  assert.match(r.stderr, /magcal verify: .*small\.csv:1: no column named 'encoder' \(reference\); columns: x, y, enc; no samples read \(PARSE_ERROR\)\n$/);
  r = run(['verify', '--calibration', join(dir, 'none.json'), csv, '--reference', 'enc']);
  assert.equal(r.status, 1);
  assert.match(r.stderr, /none\.json: cannot open/);
  r = run(['verify', '--calibration', cal, csv, '--reference', 'enc', '--zero', 'median']);
  assert.equal(r.status, 2);
  assert.match(r.stderr, /--zero: 'median' is not overall, azimuth or none/);
  r = run(['verify', '--calibration', cal, csv, '--reference', 'enc', '--json']);
  assert.equal(r.status, 0, r.stderr);
  assert.equal(JSON.parse(r.stdout).coefficients, null, 'one sample determines no deviation');
});

const rig = fileURLToPath(new URL('../../tests/data/verify-rig.csv', import.meta.url));
const rigCal = fileURLToPath(new URL('../../tests/data/verify-cal.json', import.meta.url));
// The same rig with the field bent by roll and heading (scripts/make-verify-rig.py).
const distorted = fileURLToPath(new URL('../../tests/data/verify-rig-distorted.csv', import.meta.url));
const distortedCal = fileURLToPath(new URL('../../tests/data/verify-cal-distorted.json', import.meta.url));

test('magcal verify finds the lag of an encoder that reads the true roll of t - 0.02 s, and scores the error without it', () => {
  const r = run(['verify', '--calibration', rigCal, rig, '--reference', 'encoder', '--json']);
  assert.equal(r.status, 0, r.stderr);
  const doc = JSON.parse(r.stdout);
  assert.equal(doc.lag.determined, true);
  assert.ok(Math.abs(doc.lag.lag - 0.02) < 0.002, `lag ${doc.lag.lag}`);
  assert.ok(doc.lag.standardError > 0 && doc.lag.standardError < 0.001);
  assert.ok(doc.lag.removed.rmsDeg < 0.5 * doc.overall.rmsDeg, `${doc.lag.removed.rmsDeg} vs ${doc.overall.rmsDeg}`);
  const t = run(['verify', '--calibration', rigCal, rig, '--reference', 'encoder']);
  assert.match(t.stdout, /reference lag: 0\.020\d* \+- /);
  // Without the time column, it says so.
  const noTime = run(['verify', '--calibration', rigCal, rig, '--reference', 'encoder', '--time-column', 'x', '--json']);
  assert.equal(noTime.status, 0, noTime.stderr);
  assert.equal(JSON.parse(noTime.stdout).lag.determined, false);
  const v = m.verify(calibrationFromJSON(readFileSync(rigCal, 'utf8')), { x: [1, 2, 3], y: [3, 2, 1] }, [0, 1, 2]);
  assert.equal(v.lag.reason, 'no time column');
});

test('the native and the Node CLI print the same verification', { skip: !native && 'MAGCAL_NATIVE_CLI not set' }, () => {
  const onRig = [[], ['--zero', 'azimuth', '--bins', '36'], ['--reference-scale', '-1', '--reference-offset', '3'], ['--fit-correction']];
  for (const [file, calFile, extra] of [...onRig.map((e) => [rig, rigCal, e]), [distorted, distortedCal, ['--fit-correction']]]) {
    const args = ['verify', '--calibration', calFile, file, '--reference', 'encoder', ...extra];
    const a = run(args), b = spawnSync(native, args, { encoding: 'utf8' });
    assert.equal(a.status, 0, a.stderr);
    assert.equal(b.status, 0, b.stderr);
    assert.equal(a.stdout, b.stdout, `text of ${extra.join(' ')}`);
    const ja = run([...args, '--json']), jb = spawnSync(native, [...args, '--json'], { encoding: 'utf8' });
    const da = JSON.parse(ja.stdout), db = JSON.parse(jb.stdout);
    assertClose(da, db, 1e-12, 'verification');
    if (ja.stdout !== jb.stdout) console.log(`# JSON of ${extra.join(' ') || 'the defaults'}: the same numbers to 1e-12, not the same bytes`);
  }
  // Errors alike.
  const bad = ['verify', '--calibration', rigCal, rig, '--reference', 'nothing'];
  const a = run(bad), b = spawnSync(native, bad, { encoding: 'utf8' });
  assert.equal(a.status, b.status);
  assert.match(b.stderr, /no column named 'nothing' \(reference\)/);
});

test('--fit-correction: no correction without a deviation of the roll (order 0 wins held out), one with it', () => {
  const none = run(['verify', '--calibration', rigCal, rig, '--reference', 'encoder', '--fit-correction', '--json']);
  assert.equal(none.status, 0, none.stderr);
  const c = JSON.parse(none.stdout).correction;
  assert.equal(c.fitted, false);
  assert.equal(c.order, 0);
  assert.equal(c.heldOut[0].order, 0);
  for (const h of c.heldOut.slice(1)) assert.ok(h.rmsDeg >= c.heldOut[0].rmsDeg, `order ${h.order}: ${h.rmsDeg} vs ${c.heldOut[0].rmsDeg}`);
  assert.match(c.reason, /no harmonic order predicts held-out samples better than none/);
  const bent = run(['verify', '--calibration', distortedCal, distorted, '--reference', 'encoder', '--fit-correction', '--json']);
  assert.equal(bent.status, 0, bent.stderr);
  const d = JSON.parse(bent.stdout).correction;
  assert.equal(d.fitted, true);
  assert.ok(d.order >= 2, `order ${d.order}`);
  // The simulator's bend is 1 deg (sin r + cos(2r + heading)): the sin r term is the part common to the headings.
  assert.ok(Math.abs(d.terms[0].sinDeg - 1) < 0.1, `a1 ${d.terms[0].sinDeg}`);
  assert.ok(d.heldOut.find((h) => h.order === d.order).rmsDeg < 0.9 * d.heldOut[0].rmsDeg);
});

test('verify({fitCorrection}): a deviation of order 3 is found on held-out azimuths and removed', () => {
  const sim = m.simulate({ seed: 43 });
  const t = sim.truth;
  const truthCal = { K: t.K, b: t.b, azimuthOffset: { m: t.m, n: t.n } };
  const dev = (deg) => 0.4 * Math.sin(deg * RAD) - 0.3 * Math.cos(2 * deg * RAD) + 0.25 * Math.sin(3 * deg * RAD);
  const flat = (fn) => Float64Array.from(sim.sets.flatMap((s) => Array.from(s.x, (_, i) => fn(s, i))));
  const samples = { x: flat((s, i) => s.x[i]), y: flat((s, i) => s.y[i]), azimuthDeg: flat((s) => s.azimuthDeg) };
  const v = m.verify(truthCal, samples, flat((s, i) => s.trueRollDeg[i] - dev(s.trueRollDeg[i])), { fitCorrection: true });
  assert.equal(v.correction.fitted, true);
  assert.ok(v.correction.order >= 3, `order ${v.correction.order}`);
  assert.ok(Math.abs(v.correction.terms[2].sinDeg - 0.25) < 0.02, `a3 ${v.correction.terms[2].sinDeg}`);
  assert.ok(v.correction.overall.rmsDeg < 0.15 && v.overall.rmsDeg > 0.3, `${v.overall.rmsDeg} -> ${v.correction.overall.rmsDeg}`);
  assert.equal(m.verify(truthCal, samples, flat((s, i) => s.trueRollDeg[i])).correction, null);
});
