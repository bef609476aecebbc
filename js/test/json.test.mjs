import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { calibrationToJSON, calibrationFromJSON, SCHEMA_VERSION } from '../src/index.node.js';
import { m, sim, bits, throwsCode } from './helpers/setup.js';

// As if parsed from a CSV with a header line: the report then carries `input`.
const nSamples = sim.sets.reduce((n, s) => n + s.x.length, 0);
const cal = m.calibrate(sim.sets, { bias: 'harmonic' }, { lines: nSamples + 1, samples: nSamples, skipped: 0, header: 1, rejected: 0, format: 'csv' });
// The text report is for people and not part of the document: the round
// trips below compare everything else.
assert.match(cal.report.text, /^input: \d+ lines: /);
delete cal.report.text;
const doc = () => JSON.parse(calibrationToJSON(cal));

/** Every number of two structures, pairwise, compared by bit pattern. */
function assertBits(a, b, path = '') {
  if (typeof a === 'number') {
    assert.equal(typeof b, 'number', path);
    if (!(Number.isNaN(a) && Number.isNaN(b))) assert.equal(bits(a), bits(b), `${path}: ${a} vs ${b}`);
    return;
  }
  if (a && typeof a === 'object') {
    assert.deepEqual(Object.keys(a), Object.keys(b), path);
    for (const k of Object.keys(a)) assertBits(a[k], b[k], `${path}.${k}`);
    return;
  }
  assert.equal(a, b, path);
}

test('round trip is bit for bit, -0 and NaN included', () => {
  assertBits(calibrationFromJSON(calibrationToJSON(cal)), cal);
  const odd = structuredClone(cal);
  odd.K[0][1] = -0;
  odd.b[0] = 5e-324;
  odd.report.predictedRollRmsDeg = NaN;
  odd.report.azimuths[0].radius = 1.7976931348623157e308;
  odd.report.azimuths[1].angleDeg = 0.1 + 0.2;
  const text = calibrationToJSON(odd);
  assert.match(text, /"predicted_roll_rms_deg": null/);
  assertBits(calibrationFromJSON(text), odd);
  assert.equal(calibrationToJSON(calibrationFromJSON(text)), text);
});

test('the document has exactly the schema keys, snake_case', () => {
  const d = doc();
  assert.deepEqual(Object.keys(d), ['schema', 'version', 'K', 'b', 'azimuth_offset', 'options', 'report']);
  assert.equal(d.schema, 'magcal.calibration');
  assert.equal(d.version, 1);  // no correction: written as version 1 (SCHEMA_VERSION, 2, is what is read)
  assert.equal(SCHEMA_VERSION, 2);
  // The options' and the report's keys are the core's tables: description.test.mjs.
  assert.deepEqual(Object.keys(d.azimuth_offset), ['m', 'n']);
});

test('minimal documents read: K and b only; options and report optional', () => {
  const c = calibrationFromJSON({ schema: 'magcal.calibration', version: 1, K: [[1, 0], [0, 1]], b: [2, 3], extra: 'ignored' });
  assert.deepEqual(c, { K: [[1, 0], [0, 1]], b: [2, 3], azimuthOffset: null });
  const r = m.apply(c, [3], [5]);
  assert.deepEqual([r.x[0], r.y[0]], [1, 2]);
  assert.equal(calibrationFromJSON(new TextEncoder().encode(JSON.stringify(doc()))).b[0], cal.b[0]);
});

test('a future version, wrong schema, missing or mistyped fields are SCHEMA_ERROR naming the field', () => {
  const bad = (mutate, re) => {
    const d = doc();
    mutate(d);
    throwsCode(() => calibrationFromJSON(JSON.stringify(d)), 'SCHEMA_ERROR', re);
  };
  bad((d) => (d.version = 3), /calibration schema version 3 is newer than this library \(2\)/);
  bad((d) => (d.correction = { order: 1, constant_deg: 0, sin_deg: [0], cos_deg: [0] }), /"correction" needs schema version 2/);
  bad((d) => ((d.version = 2), (d.correction = { order: 2, constant_deg: 0, sin_deg: [0], cos_deg: [0, 0] })), /"correction.sin_deg" must be an array of 2 numbers/);
  bad((d) => (d.version = '1'), /field "version" must be an integer/);
  bad((d) => (d.version = 0), /not valid/);
  bad((d) => (d.schema = 'other'), /field "schema" must be "magcal.calibration"/);
  bad((d) => delete d.schema, /missing required field "schema"/);
  bad((d) => delete d.K, /missing required field "K"/);
  bad((d) => delete d.b, /missing required field "b"/);
  bad((d) => (d.K = [[1, 0]]), /field "K" must be an array of 2 rows/);
  bad((d) => (d.K[1][0] = 'x'), /field "K\[1\]\[0\]" must be a finite number/);
  bad((d) => (d.b = [1, null]), /field "b\[1\]"/);
  bad((d) => (d.azimuth_offset = { m: [0, 0] }), /missing field "azimuth_offset.n"/);
  bad((d) => delete d.options.fit, /missing field "options.fit"/);
  bad((d) => (d.options.reject_outliers = 'yes'), /field "options.reject_outliers" must be true or false/);
  bad((d) => (d.report.azimuths[3].samples = 1.5), /field "report.azimuths\[3\].samples" must be an integer/);
  bad((d) => (d.report.quality.reasons = 'none'), /field "report.quality.reasons" must be an array/);
  bad((d) => (d.report = []), /field "report" must be an object/);
  throwsCode(() => calibrationFromJSON('[1, 2]'), 'SCHEMA_ERROR', /not a JSON object/);
  throwsCode(() => calibrationToJSON({ K: [[1, 0], [0, 1]] }), 'SCHEMA_ERROR', /missing field "b"/);
});

test('text that is not JSON is PARSE_ERROR; an oversized document LIMIT_EXCEEDED', () => {
  throwsCode(() => calibrationFromJSON('{"schema": '), 'PARSE_ERROR', /malformed/);
  throwsCode(() => calibrationFromJSON('\u00ff\u00fe garbage'), 'PARSE_ERROR');
  throwsCode(() => calibrationFromJSON(' '.repeat((16 << 20) + 1)), 'LIMIT_EXCEEDED');
});

test('the written keys are exactly those of docs/calibration-json.md', () => {
  const md = readFileSync(new URL('../../docs/calibration-json.md', import.meta.url), 'utf8');
  const example = JSON.parse(md.split('```json')[1].split('```')[0]);
  const shape = (v) => (Array.isArray(v) ? (v.length && typeof v[0] === 'object' && !Array.isArray(v[0]) ? [shape(v[0])] : 'array')
    : v && typeof v === 'object' ? Object.fromEntries(Object.keys(v).sort().map((k) => [k, shape(v[k])])) : typeof v);
  // The example shows both centre tests tried (the offset model refused,
  // the drift taken), as on a capture whose centres drift during the turns.
  const drifting = m.simulate({ seed: 5, driftPerTurn: 20 });
  const n = drifting.sets.reduce((k, s) => k + s.x.length, 0);
  const dcal = m.calibrate(drifting.sets, { bias: 'harmonic' }, { lines: n + 1, samples: n, skipped: 0, header: 1, rejected: 0, format: 'csv' });
  delete dcal.report.text;
  const written = JSON.parse(calibrationToJSON(dcal));
  assert.equal(written.report.centre_model.accepted, false);
  assert.equal(written.report.centre_drift.accepted, true);
  assert.deepEqual(shape(written), shape(example));
  // Where a test is not tried its group is null (here the drift model's,
  // after the offset model was taken), with the same keys otherwise.
  assert.equal(doc().report.centre_drift, null);
  assert.deepEqual(Object.keys(doc().report), Object.keys(written.report));
});
