// calibrateMany() and the batch summary (js/src/batch.js): per-unit results
// with the failures isolated, and the CSV rows of `magcal batch --summary`,
// whose columns are the core's table. With MAGCAL_NATIVE_CLI set, the
// native CLI's summary of the same capture is compared field by field.
import test from 'node:test';
import assert from 'node:assert/strict';
import { createHash } from 'node:crypto';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { LIBRARY_VERSION, SUMMARY_COLUMNS, batchSummaryCsv, numberText, summaryFields, summaryRecord } from '../src/index.node.js';
import { m } from './helpers/setup.js';

const capturePath = fileURLToPath(new URL('../../examples/data/capture.csv', import.meta.url));
const captureBytes = readFileSync(capturePath);
const FIXED = '2026-12-24T12:00:00Z';
const NUMBER_COLUMNS = ['predicted_roll_rms_deg', 'k11', 'k12', 'k21', 'k22', 'b_x', 'b_y'];

/** The capture as the CLI reads it: parsed, grouped by azimuth, with the parser's line counts. */
function parseCapture(bytes) {
  const p = m.createStreamParser();
  const batches = [p.feed(bytes), p.finish()];
  const counts = p.counts;
  const labels = p.labels;
  return { sets: m.groupByAzimuth(batches, labels), input: counts };
}

const ring = (n, r = 1000, cx = 0) => ({
  x: Array.from({ length: n }, (_, i) => cx + r * Math.cos((2 * Math.PI * i) / n)),
  y: Array.from({ length: n }, (_, i) => r * Math.sin((2 * Math.PI * i) / n)),
});

test('numberText writes what C++ std::to_chars writes (the CLI summary)', () => {
  const cases = [
    [1.5, '1.5'], [100, '100'], [0.00025, '0.00025'], [1e-7, '1e-07'], [2.5e-7, '2.5e-07'], [-3.25e-5, '-3.25e-05'],
    [1e21, '1e+21'], [123456789012345680000, '123456789012345683968'], [1234567, '1234567'], [0, '0'], [-0, '-0'],
    [0.1, '0.1'], [1 / 3, '0.3333333333333333'], [4000.000000000001, '4000.000000000001'], [1e16, '1e+16'],
    [12345678901234567000, '12345678901234567168'], [1e23, '1e+23'], [5e-324, '5e-324'], [NaN, ''], [Infinity, ''], [-Infinity, ''],
  ];
  for (const [v, want] of cases) assert.equal(numberText(v), want, String(v));
  for (const v of [Math.PI, -Math.E * 1e-9, 6.02214076e23, 5e-324, Number.MAX_VALUE]) assert.equal(Number(numberText(v)), v);
});

test('calibrateMany: each unit as calibrate() would, a failure its own result', () => {
  const good = parseCapture(captureBytes);
  const results = m.calibrateMany([
    { unit: 'SN-1', ...good },
    { unit: 'SN-2', sets: [{ azimuthDeg: 0, ...ring(100) }, { azimuthDeg: 90, ...ring(4) }] },
    { unit: 'SN-3', sets: 'not sets' },
    { unit: 'SN-4', ...good, options: { method: 'mse' } },
  ]);
  assert.deepEqual(results.map((r) => [r.unit, r.status, r.code]),
    [['SN-1', 'ok', null], ['SN-2', 'failed', 'TOO_FEW_SAMPLES'], ['SN-3', 'failed', 'INVALID_ARGUMENT'], ['SN-4', 'ok', null]]);
  assert.match(results[1].message, /set 1 \(azimuth 90 deg\).*4 usable samples/);
  assert.equal(results[1].calibration, null);
  const alone = m.calibrate(good.sets, {}, good.input);
  assert.deepEqual(results[0].calibration.K, alone.K);
  assert.deepEqual(results[0].calibration.b, alone.b);
  assert.equal(results[3].calibration.options.method, 'mse', "a unit's own options over the call's");
  assert.equal(results[0].calibration.options.method, 'joint');
  // minGrade: graded worse is low_grade, its calibration kept.
  const graded = m.calibrateMany([{ unit: 'one', sets: [{ azimuthDeg: 0, ...ring(200) }] }], { minGrade: 'A' });
  assert.equal(graded[0].status, 'low_grade');
  assert.match(graded[0].message, /^grade [B-F] is below minGrade A$/);
  assert.ok(graded[0].calibration);
  assert.throws(() => m.calibrateMany('x'), { code: 'INVALID_ARGUMENT', message: /units must be an array/ });
  assert.throws(() => m.calibrateMany([{ sets: [] }]), { code: 'INVALID_ARGUMENT', message: /units\[0\]\.unit/ });
  assert.throws(() => m.calibrateMany([], { minGrade: 'G' }), { code: 'INVALID_ARGUMENT', message: /minGrade/ });
});

test("calibrateMany: the core's calibrate_many, each result calibrate()'s in full, in input order", () => {
  const good = parseCapture(captureBytes);
  const units = [
    { unit: 'a', ...good },
    { unit: 'b', ...good, options: { minCoverageDeg: 500 } },
    { unit: 'c', sets: [{ azimuthDeg: 0, ...ring(200) }, { azimuthDeg: 90, ...ring(150) }], options: { preset: 'document' } },
    { unit: 'd', sets: { xy: new Float64Array(8), counts: [3], azimuthsDeg: [0] } },
    { unit: 'e', ...good, options: { method: 'mse' } },
  ];
  const results = m.calibrateMany(units);
  assert.deepEqual(results.map((r) => r.unit), ['a', 'b', 'c', 'd', 'e']);
  units.forEach((u, i) => {
    let alone;
    try {
      alone = m.calibrate(u.sets, u.options ?? {}, u.input ?? null);
    } catch (e) {
      alone = e;
    }
    if (alone instanceof Error) {
      assert.equal(results[i].status, 'failed', u.unit);
      assert.equal(results[i].code, /** @type {any} */ (alone).code, u.unit);
      assert.equal(results[i].message, alone.message, u.unit);
    } else {
      assert.equal(JSON.stringify(results[i].calibration), JSON.stringify(alone), `${u.unit}: the whole result`);
    }
  });
  assert.deepEqual(results.map((r) => r.status), ['ok', 'failed', 'ok', 'failed', 'ok']);
  assert.equal(results[1].code, 'INVALID_ARGUMENT');
  assert.deepEqual(m.calibrateMany([]), []);
});

test('the summary CSV: the CLI columns, numbers only for calibrated units, quoting', () => {
  assert.equal(SUMMARY_COLUMNS.length, 18);
  assert.deepEqual([SUMMARY_COLUMNS[0], SUMMARY_COLUMNS[7], SUMMARY_COLUMNS[17]], ['unit', 'k11', 'created_utc']);
  const good = parseCapture(captureBytes);
  const [ok, bad] = m.calibrateMany([
    { unit: 'SN-1', ...good },
    { unit: 'SN-2', sets: [{ azimuthDeg: 0, ...ring(100) }, { azimuthDeg: 90, ...ring(4) }] },
  ]);
  const rOk = summaryRecord(ok, { file: 'a,b.csv', createdUtc: FIXED });
  const rBad = summaryRecord(bad, { createdUtc: FIXED });
  assert.equal(rOk.k11, ok.calibration.K[0][0]);
  assert.equal(rOk.k21, ok.calibration.K[1][0]);
  assert.equal(rOk.bY, ok.calibration.b[1]);
  assert.equal(rOk.grade, ok.calibration.report.quality.grade);
  assert.equal(rOk.libraryVersion, LIBRARY_VERSION);
  assert.match(LIBRARY_VERSION, /^\d+\.\d+\.\d+$/);
  const azimuths = ok.calibration.report.azimuths;
  assert.equal(rOk.samplesUsed, azimuths.reduce((n, a) => n + a.used, 0));
  assert.equal(rOk.samplesRejected + rOk.samplesUsed, good.input.samples + good.input.rejected);
  const lines = batchSummaryCsv([rOk, rBad]).split('\n');
  assert.equal(lines.length, 4);
  assert.equal(lines[0], SUMMARY_COLUMNS.join(','));
  assert.ok(lines[1].startsWith('SN-1,"a,b.csv",,'), lines[1]);
  assert.equal(lines[3], '');
  const badFields = summaryFields(rBad);
  for (const c of NUMBER_COLUMNS) assert.equal(badFields[SUMMARY_COLUMNS.indexOf(c)], '', c);
  assert.equal(badFields[SUMMARY_COLUMNS.indexOf('status')], 'failed');
  assert.ok(lines[2].includes(`"${bad.message}"`) || lines[2].includes(bad.message), lines[2]);
});

const native = process.env.MAGCAL_NATIVE_CLI;
test('the summary equals the native CLI batch summary of the same capture', { skip: !native && 'MAGCAL_NATIVE_CLI not set' }, () => {
  const dir = mkdtempSync(join(tmpdir(), 'magcal-batch-'));
  try {
    const summary = join(dir, 'summary.csv');
    const r = spawnSync(native, ['batch', capturePath, '--summary', summary, '--fixed-time', FIXED], { encoding: 'utf8' });
    assert.equal(r.status, 0, r.stderr);
    const text = readFileSync(summary, 'utf8');
    const [header, row] = text.split('\n');
    assert.equal(header, SUMMARY_COLUMNS.join(','), 'the same columns');
    const nat = row.split(',');
    const [result] = m.calibrateMany([{ unit: 'capture', ...parseCapture(captureBytes) }]);
    const record = summaryRecord(result, {
      file: capturePath, inputSha256: createHash('sha256').update(captureBytes).digest('hex'), createdUtc: FIXED,
    });
    const js = summaryFields(record);
    SUMMARY_COLUMNS.forEach((c, i) => {
      if (!NUMBER_COLUMNS.includes(c)) return assert.equal(js[i], nat[i], c);
      const a = Number(js[i]), b = Number(nat[i]);
      assert.ok(Math.abs(a - b) <= 1e-12 * Math.max(Math.abs(b), 1e-3), `${c}: ${js[i]} vs ${nat[i]}`);
    });
    // The native numbers written by the package: the same bytes.
    for (const c of NUMBER_COLUMNS) {
      const key = Object.keys(record)[SUMMARY_COLUMNS.indexOf(c)];
      record[key] = Number(nat[SUMMARY_COLUMNS.indexOf(c)]);
    }
    assert.equal(batchSummaryCsv([record]), text);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});
