// "magcal.session" v1: bit-for-bit round trip, validation on read, and the
// storage helper when the quota is full.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { CaptureSession, createSessionStore, autoSave, calibrationHeader } from '../../src/capture/index.js';
import { m, sim, fill, bitsEqual } from './fixtures.js';

test('toJSON/fromJSON round-trips every sample, option and the calibration bit for bit', () => {
  const s = fill(new CaptureSession(m, { turnSelection: 'one', maxTotalSamples: 50_000, calibrateOptions: { preset: 'document' } }));
  s.selectTurns(45, 'all');
  s.setSourceFormat({ header: ['t', 'x', 'y'], delimiter: '\t' });
  const cal = s.calibrate();
  assert.ok(s.calibrationCurrent);
  // Values decimal JSON would not keep: -0, a subnormal, extremes.
  s.setAzimuth(400);
  s.addSamples({ x: [-0, 5e-324, 1.7976931348623157e308], y: [0.1 + 0.2, -1e-300, 2 ** 52 + 1], t: [-0, 2, 3] });
  s.setAzimuth(45);
  const text = JSON.stringify(s);
  const r = CaptureSession.fromJSON(m, text);
  assert.equal(r.checksum(), s.checksum());
  assert.deepEqual(r.azimuthsDeg, s.azimuthsDeg);
  for (const a of s.azimuthsDeg) {
    const p = s.samples(a), q = r.samples(a);
    assert.ok(bitsEqual(p.x, q.x) && bitsEqual(p.y, q.y) && bitsEqual(p.t, q.t), `azimuth ${a}`);
  }
  assert.ok(Object.is(r.samples(400).x[0], -0) && Object.is(r.samples(400).t[0], -0));
  assert.deepEqual(r.options.calibrateOptions, { preset: 'document' });
  assert.equal(r.options.maxTotalSamples, 50_000);
  assert.equal(r.currentAzimuthDeg, 45);
  assert.deepEqual(r.sourceFormat, s.sourceFormat);
  assert.equal(r.set(45).selection, 'all');
  assert.equal(r.set(90).selection, 0);
  assert.deepEqual(r.calibration.K, cal.K);
  assert.deepEqual(r.calibration.b, cal.b);
  assert.deepEqual(r.calibration.report.optimalCentre, cal.report.optimalCentre);
  assert.ok(!r.calibrationCurrent, 'stale stays stale');
  const again = JSON.parse(JSON.stringify(r));
  const first = JSON.parse(text);
  delete again.savedAt, delete first.savedAt;
  assert.deepEqual(again, first, 'a second round trip writes the same document');
  // The restored session keeps capturing and calibrates the same.
  s.removeAzimuth(400), r.removeAzimuth(400);
  assert.deepEqual(r.calibrate().K, s.calibrate().K);
  assert.deepEqual(r.calibrate().K, cal.K);
  s.close(), r.close();
});

test('fromJSON rejects damaged or foreign documents naming the field', () => {
  const s = fill(new CaptureSession(m), sim.sets.slice(0, 2));
  const good = s.toJSON();
  const bad = (mutate, re, code = 'SCHEMA_ERROR') => {
    const d = structuredClone(good);
    mutate(d);
    assert.throws(() => CaptureSession.fromJSON(m, d), (e) => {
      assert.equal(e.code, code);
      assert.match(e.message, re);
      return true;
    });
  };
  assert.throws(() => CaptureSession.fromJSON(m, '{nope'), (e) => e.code === 'PARSE_ERROR');
  bad((d) => (d.schema = 'magcal.calibration'), /"schema" must be "magcal.session"/);
  bad((d) => (d.version = 2), /version 2 is newer/);
  bad((d) => delete d.azimuths, /"azimuths" must be an array/);
  bad((d) => (d.azimuths[1].count = 361), /azimuths\[1\]\.x" holds 3840 base64 characters, expected 3852/);
  bad((d) => (d.azimuths[0].y = d.azimuths[0].y.replace(/^./, '*')), /azimuths\[0\]\.y" is not valid base64/);
  bad((d) => (d.azimuths[0].selection = 'some'), /selection/);
  bad((d) => (d.currentAzimuthDeg = 7), /currentAzimuthDeg/);
  bad((d) => (d.options.maxTotalSamples = -1), /options.*maxTotalSamples/);
  bad((d) => (d.calibration = { schema: 'magcal.calibration', version: 9, K: [[1, 0], [0, 1]], b: [0, 0] }), /calibration.*newer/);
  s.close();
});

/** localStorage stand-in with a quota in characters. */
function fakeStorage(quota) {
  const items = new Map();
  return {
    items,
    getItem: (k) => items.get(k) ?? null,
    setItem(k, v) {
      if (v.length > quota) throw Object.assign(new Error('quota'), { name: 'QuotaExceededError' });
      items.set(k, v);
    },
    removeItem: (k) => items.delete(k),
  };
}

test('storage: saves, peeks, restores; a full quota is reported and the session stays intact', () => {
  const s = fill(new CaptureSession(m));
  const sum = s.checksum();
  const store = createSessionStore({ storage: fakeStorage(1e7) });
  const ok = store.save(s);
  assert.equal(ok.ok, true);
  assert.equal(store.peek().totalSamples, 2880);
  assert.equal(store.load(m).checksum(), sum);

  const full = createSessionStore({ storage: fakeStorage(1000) });
  const r = full.save(s);
  assert.equal(r.ok, false);
  assert.equal(r.reason, 'quota');
  assert.match(r.message, /storage is full.*NOT saved, export it/);
  assert.equal(s.checksum(), sum);
  assert.equal(full.load(m), null);

  const small = createSessionStore({ storage: fakeStorage(1e7), maxChars: 5000 });
  assert.equal(small.save(s).reason, 'too-large');
  assert.equal(createSessionStore({ storage: null }).save(s).reason, 'unavailable');
  s.close();
});

test('autoSave saves once per burst of changes and reports each result', async () => {
  const s = new CaptureSession(m);
  const storage = fakeStorage(1e7);
  const results = [];
  const saver = autoSave(s, createSessionStore({ storage }), { delayMs: 20, onResult: (r) => results.push(r) });
  for (let i = 0; i < 50; i++) s.addSample(i, 2 * i);
  assert.ok(saver.pending);
  await new Promise((r) => setTimeout(r, 60));
  assert.equal(results.length, 1);
  assert.equal(results[0].samples, 50);
  s.addSample(1, 1);
  assert.equal(saver.flush().samples, 51);
  saver.stop();
  s.close();
});

test('calibrationHeader writes C that reads back the same doubles', () => {
  const text = calibrationHeader({ K: [[1, -0.11184530856184241], [1e-7, 2]], b: [1500, -900.0150106848547] });
  assert.match(text, /static const double MAGCAL_K\[2\]\[2\] = \{\{1\.0, -0\.11184530856184241\}, \{1e-7, 2\.0\}\};/);
  assert.match(text, /static const double MAGCAL_B\[2\] = \{1500\.0, -900\.0150106848547\};/);
});

test('fromJSONAsync reads columns given as Float64Arrays (a binary store\'s form) in steps, bit for bit; a wrong length names the field', async () => {
  const s = fill(new CaptureSession(m, {}));
  s.setAzimuth(400);
  s.addSamples({ x: [-0, 5e-324], y: [0.1 + 0.2, -1e-300], t: [-0, 2] });
  const doc = JSON.parse(JSON.stringify(s));
  // The same document with its columns as arrays of doubles instead of base64.
  for (const a of doc.azimuths) Object.assign(a, s.samples(a.azimuthDeg));
  let pauses = 0;
  const r = await CaptureSession.fromJSONAsync(m, doc, async () => { pauses++; });
  assert.equal(r.checksum(), s.checksum());
  assert.ok(Object.is(r.samples(400).x[0], -0));
  assert.ok(pauses > s.azimuthsDeg.length, `paused between azimuths (${pauses})`);
  assert.deepEqual(r.coverage(), s.coverage(), 'the live fits rebuilt in steps give the same coverage');
  doc.azimuths[1].x = doc.azimuths[1].x.subarray(1);
  assert.throws(() => CaptureSession.fromJSON(m, doc), /field "azimuths\[1\]\.x" holds \d+ doubles, expected \d+/);
  r.close();
  s.close();
});

test('an azimuth\'s epoch changes when its samples are removed, not when samples are appended', () => {
  const s = fill(new CaptureSession(m, {}));
  const set = s.set(0);
  const e = set.epoch;
  s.addSamples({ x: [1, 2], y: [3, 4], azimuthDeg: [0, 0] });
  assert.equal(set.epoch, e);
  s.redo(0);
  assert.equal(set.epoch, e + 1);
  s.close();
});
