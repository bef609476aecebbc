// The bad-input table of docs/bad-inputs.md, JS layer: one test per row
// (named "bad input: <row>"), each asserting the specific MagcalError code,
// the gist of its message, and that the instance (and any parser given)
// still works afterwards. Wrong JS types have their own row here and more
// cases in errors.test.mjs; the memory caps are in memory-cap.test.mjs.
import test from 'node:test';
import assert from 'node:assert/strict';
import { calibrationFromJSON } from '../src/index.node.js';
import { m, throwsCode } from './helpers/setup.js';

/** Samples on an exact ellipse (semi-axes 100, 80, tilted 10 deg) over `arcDeg`. */
function ring(n, arcDeg = 360, cx = 500, cy = 300) {
  const x = new Float64Array(n), y = new Float64Array(n);
  const t = (10 * Math.PI) / 180;
  for (let i = 0; i < n; i++) {
    const ph = ((arcDeg * i) / n) * (Math.PI / 180);
    const u = 100 * Math.cos(ph), v = 80 * Math.sin(ph);
    x[i] = cx + u * Math.cos(t) - v * Math.sin(t);
    y[i] = cy + u * Math.sin(t) + v * Math.cos(t);
  }
  return { x, y };
}
const one = (pts, options) => m.calibrate([{ azimuthDeg: 45, ...pts }], options);
const raw = { rejectOutliers: false, excludeSaturated: false, minCoverageDeg: 0 };
const identity = { K: [[1, 0], [0, 1]], b: [0, 0] };

/** The instance survived: not aborted, and a good calibration still works. */
function stillWorks() {
  assert.equal(m.aborted, false);
  const r = m.calibrate([{ azimuthDeg: 0, ...ring(120) }, { azimuthDeg: 180, ...ring(120, 360, 510, 290) }]);
  assert.equal(r.report.azimuths.length, 2);
}
/** The parser still reads a good line after whatever came before. */
function parserStillWorks(p) {
  const b = p.feed('\n11,22\n');
  assert.equal(b.x[b.count - 1], 11);
  assert.equal(b.y[b.count - 1], 22);
  p.close();
}
const doc = (over) => ({ schema: 'magcal.calibration', version: 1, K: [[1, 0], [0, 1]], b: [0, 0], ...over });

test('bad input: empty input', () => {
  throwsCode(() => m.calibrate([]), 'TOO_FEW_SAMPLES', /no data sets/);
  throwsCode(() => m.calibrate([{ azimuthDeg: 0, x: [], y: [] }]), 'TOO_FEW_SAMPLES', /set 0/);
  throwsCode(() => m.calibrate({ xy: [], counts: [], azimuthsDeg: [] }), 'TOO_FEW_SAMPLES');
  throwsCode(() => m.fitEllipse([]), 'TOO_FEW_SAMPLES');
  throwsCode(() => calibrationFromJSON(''), 'PARSE_ERROR');
  const p = m.createStreamParser();
  assert.equal(p.feed('').count, 0);
  assert.equal(p.feed(new Uint8Array(0)).count, 0);
  assert.equal(p.rejectedCount, 0);
  assert.equal(m.apply(identity, [], []).x.length, 0);
  parserStillWorks(p);
  stillWorks();
});

test('bad input: fewer than 5 samples in a set', () => {
  const four = ring(4);
  throwsCode(() => m.calibrate([{ azimuthDeg: 0, ...ring(100) }, { azimuthDeg: 90, ...four }]), 'TOO_FEW_SAMPLES',
    /set 1 \(azimuth 90 deg\).*4 usable samples/);
  throwsCode(() => m.fitEllipse(four, { method: 'lsq' }), 'TOO_FEW_SAMPLES');
  stillWorks();
});

test('bad input: one set', () => {
  const r = one(ring(200));
  assert.notEqual(r.report.quality.grade, 'A');
  assert.ok(r.report.quality.reasons.some((s) => /only 1 azimuth/.test(s)), r.report.quality.reasons.join('; '));
  throwsCode(() => one(ring(200), { bias: 'harmonic' }), 'INVALID_ARGUMENT', /bias/);
  stillWorks();
});

test('bad input: NaN or infinity anywhere', () => {
  for (const bad of [NaN, Infinity, -Infinity]) {
    const pts = ring(50);
    pts.y[17] = bad;
    throwsCode(() => one(pts, raw), 'NON_FINITE', /sample 17/);
    throwsCode(() => m.fitEllipse(pts), 'NON_FINITE', /17/);
  }
  throwsCode(() => m.calibrate([{ azimuthDeg: Infinity, ...ring(50) }]), 'INVALID_ARGUMENT', /azimuthDeg/);
  // NaN is an unknown azimuth (a labelled set): the mean bias, no error.
  assert.ok(Number.isNaN(m.calibrate([{ azimuthDeg: NaN, ...ring(50) }]).report.azimuths[0].azimuthDeg));
  throwsCode(() => m.calibrate({ xy: new Float64Array(20), counts: [10], azimuthsDeg: [Infinity] }), 'INVALID_ARGUMENT', /azimuthsDeg\[0\]/);
  throwsCode(() => one(ring(50), { outlierSigma: NaN }), 'INVALID_ARGUMENT', /outlierSigma|outlier_sigma/);
  throwsCode(() => one(ring(50), { saturationLow: -Infinity, saturationHigh: Infinity }), 'INVALID_ARGUMENT', /saturation/);
  throwsCode(() => m.apply({ K: [[1, 0], [0, NaN]], b: [0, 0] }, [1], [1]), 'INVALID_ARGUMENT', /calibration\.K\[1\]\[1\]/);
  // A sample that is NaN is applied to NaN, not an error.
  const a = m.apply(identity, [NaN, 0], [1, 5]);
  assert.ok(Number.isNaN(a.x[0]) && Number.isNaN(a.rollDeg[0]));
  assert.equal(a.y[1], 5);
  // In text: rejected lines, never samples.
  const p = m.createStreamParser();
  assert.equal(p.feed('x,y\nnan,1\n1,inf\n1e999,2\n-Infinity,3\n').count, 0);
  assert.equal(p.rejectedCount, 4);
  assert.equal(p.rejected[0].code, 'PARSE_ERROR');
  assert.equal(p.rejected[0].line, 2);
  parserStillWorks(p);
  // In a calibration document: NaN is not JSON; a finite check names the field.
  throwsCode(() => calibrationFromJSON('{"schema":"magcal.calibration","version":1,"K":[[NaN,0],[0,1]],"b":[0,0]}'), 'PARSE_ERROR');
  throwsCode(() => calibrationFromJSON(doc({ b: [0, Infinity] })), 'SCHEMA_ERROR', /b\[1\]/);
  stillWorks();
});

test('bad input: all samples equal', () => {
  const same = { x: new Float64Array(20).fill(7), y: new Float64Array(20).fill(-3) };
  for (const method of ['lsq', 'direct', 'taubin', 'geometric', 'lsq_origin'])
    throwsCode(() => m.fitEllipse(same, { method }), 'DEGENERATE', /all samples are equal/);
  throwsCode(() => one(same, raw), 'DEGENERATE', /set 0/);
  // Defaults: a constant set is one clipping plateau, every sample excluded.
  throwsCode(() => one(same), 'TOO_FEW_SAMPLES', /0 usable samples/);
  stillWorks();
});

test('bad input: collinear samples', () => {
  const x = Float64Array.from({ length: 30 }, (_, i) => i);
  const line = { x, y: x.map((v) => 2 * v + 1) };
  for (const method of ['lsq', 'direct', 'taubin', 'geometric']) throwsCode(() => m.fitEllipse(line, { method }), 'DEGENERATE');
  throwsCode(() => one(line), 'DEGENERATE', /collinear/);
  stillWorks();
});

test('bad input: a tiny arc', () => {
  throwsCode(() => one(ring(100, 20)), 'INSUFFICIENT_COVERAGE', /covers only .*minimum 90/);
  stillWorks();
});

test('bad input: a hyperbola or parabola fit', () => {
  const t = Array.from({ length: 41 }, (_, i) => (i - 20) / 10);
  const hyp = { x: [...t.map(Math.cosh), ...t.map((v) => -Math.cosh(v))], y: [...t.map(Math.sinh), ...t.map(Math.sinh)] };
  const u = Array.from({ length: 61 }, (_, i) => i - 30);
  const par = { x: u, y: u.map((v) => 0.1 * v * v) };
  for (const pts of [hyp, par]) {
    for (const method of ['lsq', 'taubin']) throwsCode(() => m.fitEllipse(pts, { method }), 'NOT_ELLIPSE', /hyperbola/);
    throwsCode(() => one(pts), 'NOT_ELLIPSE');
    throwsCode(() => one(pts, { preset: 'document' }), 'NOT_ELLIPSE');
  }
  stillWorks();
});

test('bad input: a conic through the origin', () => {
  const ph = Array.from({ length: 100 }, (_, i) => (2 * Math.PI * i) / 100);
  const pts = { x: ph.map((p) => 1000 + 1000 * Math.cos(p)), y: ph.map((p) => 800 * Math.sin(p)) };
  throwsCode(() => m.fitEllipse(pts, { method: 'lsq_origin' }), 'SINGULAR', /passes through the origin/);
  throwsCode(() => m.calibrate([{ azimuthDeg: 0, ...pts }, { azimuthDeg: 90, ...pts }], { preset: 'document', fit: 'lsq_origin' }),
    'SINGULAR', /set 0/);
  assert.ok(Math.abs(m.fitEllipse(pts, { method: 'lsq' }).centre[0] - 1000) < 1e-6);
  stillWorks();
});

test('bad input: values near the double range', () => {
  for (const scale of [1e300, 1e150, 1e100]) {
    const { x, y } = ring(40);
    const big = { x: x.map((v) => v * scale), y: y.map((v) => v * scale) };
    // calibrate() refuses coordinates past the core's limit (1e15) where they enter.
    throwsCode(() => one(big), 'INVALID_ARGUMENT', /beyond the limit/);
    throwsCode(() => m.fitEllipse(big), 'NON_FINITE', /overflow/);
  }
  const { x, y } = ring(40);
  throwsCode(() => one({ x: x.map((v) => v * 1e-310), y: y.map((v) => v * 1e-310) }), 'DEGENERATE');
  const a = m.apply(identity, [Number.MAX_VALUE], [-Number.MAX_VALUE]);
  assert.equal(a.x[0], Number.MAX_VALUE);
  assert.ok(Math.abs(a.rollDeg[0] + 45) < 1e-9);
  stillWorks();
});

test('bad input: mismatched array lengths', () => {
  const { x, y } = ring(50);
  throwsCode(() => one({ x, y: y.subarray(1) }), 'SIZE_MISMATCH', /x has 50 values, y has 49/);
  throwsCode(() => m.fitEllipse({ x, y: y.subarray(2) }), 'SIZE_MISMATCH');
  throwsCode(() => m.fitEllipse([1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]), 'SIZE_MISMATCH', /even/);
  throwsCode(() => m.calibrate({ xy: new Float64Array(20), counts: [4, 4], azimuthsDeg: [0, 1] }), 'SIZE_MISMATCH', /add up to 8/);
  throwsCode(() => m.calibrate({ xy: new Float64Array(20), counts: [10], azimuthsDeg: [0, 1] }), 'SIZE_MISMATCH');
  throwsCode(() => m.apply(identity, [1, 2], [1]), 'SIZE_MISMATCH');
  stillWorks();
});

test('bad input: null and undefined in place of data', () => {
  throwsCode(() => m.calibrate(null), 'INVALID_ARGUMENT');
  throwsCode(() => m.calibrate(undefined), 'INVALID_ARGUMENT');
  throwsCode(() => m.calibrate([{ azimuthDeg: 0, x: null, y: null }]), 'INVALID_ARGUMENT', /sets\[0\]\.x/);
  throwsCode(() => m.fitEllipse(null), 'INVALID_ARGUMENT');
  throwsCode(() => m.apply(null, [1], [1]), 'INVALID_ARGUMENT');
  throwsCode(() => m.apply(identity, null, null), 'INVALID_ARGUMENT');
  const p = m.createStreamParser();
  throwsCode(() => p.feed(null), 'INVALID_ARGUMENT', /feed\(\) takes/);
  throwsCode(() => p.feed(undefined), 'INVALID_ARGUMENT');
  throwsCode(() => calibrationFromJSON(null), 'SCHEMA_ERROR');
  parserStillWorks(p);
  stillWorks();
});

test('bad input: options out of range', () => {
  const pts = ring(60);
  const cases = [
    [{ method: 'best' }, /^options\.method: unknown value 'best' \(mse, traditional, joint\)$/],
    [{ fit: 'ransac' }, /options\.fit/],
    [{ kForm: 'x' }, /options\.kForm/],
    [{ radius: 'big' }, /options\.radius/],
    [{ bias: 'median' }, /options\.bias/],
    [{ radius: 'reference', referenceRadius: 0 }, /reference_?[Rr]adius/],
    [{ minCoverageDeg: 400 }, /min_?[Cc]overage_?[Dd]eg/],
    [{ outlierSigma: 0 }, /outlier_?[Ss]igma/],
    [{ maxIterations: 0 }, /max_?[Ii]terations/],
    [{ maxIterations: 10001 }, /max_?[Ii]terations/],
    [{ maxIterations: 1.5 }, /maxIterations must be an integer/],
    [{ preset: 'fast' }, /options\.preset/],
    [{ methd: 'mse' }, /unknown option 'methd'/],
  ];
  for (const [o, re] of cases) throwsCode(() => one(pts, o), 'INVALID_ARGUMENT', re);
  throwsCode(() => m.createStreamParser({ maxLineLength: 15 }), 'INVALID_ARGUMENT', /max_line_length = 15: must be in \[16, 16777216\]/);
  throwsCode(() => m.createStreamParser({ maxLineLength: (1 << 24) + 1 }), 'INVALID_ARGUMENT', /max_line_length/);
  throwsCode(() => m.createStreamParser({ maxSamples: -1 }), 'INVALID_ARGUMENT', /maxSamples/);
  throwsCode(() => m.createStreamParser({ delimiter: ',,' }), 'INVALID_ARGUMENT', /delimiter/);
  throwsCode(() => m.simulate({ samplesPerTurn: 2 }), 'INVALID_ARGUMENT');
  stillWorks();
});

test('bad input: a delimiter that can be part of a number', () => {
  // The core's rule (magcal::valid_delimiter), at create as in the C API.
  for (const delimiter of ['7', '.', '-', 'e', '*'])
    throwsCode(() => m.createStreamParser({ delimiter }), 'INVALID_ARGUMENT', /delimiter .*cannot separate numbers/);
  stillWorks();
});

test('bad input: wrong types from JS (strings, objects, sparse arrays)', () => {
  const { x, y } = ring(50);
  const set = (over) => [{ azimuthDeg: 0, x, y, ...over }];
  throwsCode(() => m.calibrate('sets'), 'INVALID_ARGUMENT', /sets must be/);
  throwsCode(() => m.calibrate(set({ x: 'abc' })), 'INVALID_ARGUMENT', /sets\[0\]\.x must be a Float64Array/);
  throwsCode(() => m.calibrate(set({ x: [1, '2', 3, 4, 5], y: [1, 2, 3, 4, 5] })), 'INVALID_ARGUMENT', /x\[1\] must be a number, got string/);
  throwsCode(() => m.calibrate(set({ x: [1, {}, 3], y: [1, 2, 3] })), 'INVALID_ARGUMENT', /x\[1\] must be a number, got object/);
  throwsCode(() => m.calibrate(set({ x: [1, [2], 3], y: [1, 2, 3] })), 'INVALID_ARGUMENT', /x\[1\] must be a number, got array/);
  throwsCode(() => m.calibrate(set({ y: [1, 2, 3, 4, 5, 6, 7, true] })), 'INVALID_ARGUMENT', /y\[7\] must be a number, got boolean/);
  throwsCode(() => m.calibrate(set({ x: [1, 2n, 3], y: [1, 2, 3] })), 'INVALID_ARGUMENT', /got bigint/);
  // eslint-disable-next-line no-sparse-arrays
  throwsCode(() => m.calibrate(set({ x: [1, , 3], y: [1, 2, 3] })), 'INVALID_ARGUMENT', /x\[1\] is missing \(sparse array\)/);
  throwsCode(() => m.calibrate(set({ x: new Array(5), y: [1, 2, 3, 4, 5] })), 'INVALID_ARGUMENT', /sparse array/);
  throwsCode(() => m.calibrate(set({ azimuthDeg: '45' })), 'INVALID_ARGUMENT', /azimuthDeg/);
  throwsCode(() => m.calibrate({ xy: { length: 4, 0: 1 }, counts: [2], azimuthsDeg: [0] }), 'INVALID_ARGUMENT');
  throwsCode(() => m.fitEllipse(new BigInt64Array(10)), 'INVALID_ARGUMENT', /BigInt/);
  throwsCode(() => m.calibrate([{ azimuthDeg: 0, x, y }], 'mse'), 'INVALID_ARGUMENT');
  throwsCode(() => m.calibrate([{ azimuthDeg: 0, x, y }], { rejectOutliers: 'yes' }), 'INVALID_ARGUMENT', /rejectOutliers/);
  throwsCode(() => m.apply({ K: 'identity', b: [0, 0] }, [1], [1]), 'INVALID_ARGUMENT', /calibration\.K/);
  throwsCode(() => m.createStreamParser({ x: {} }), 'INVALID_ARGUMENT', /options\.x/);
  throwsCode(() => m.createStreamParser().feed(12), 'INVALID_ARGUMENT', /got number/);
  throwsCode(() => calibrationFromJSON(doc({ K: [[1, 0], [0, '1']] })), 'SCHEMA_ERROR', /K\[1\]\[1\]/);
  throwsCode(() => calibrationFromJSON(doc({ version: '1' })), 'SCHEMA_ERROR', /version/);
  stillWorks();
});

test('bad input: a 10 MB line without a newline', () => {
  const big = '7'.repeat(10 * 1024 * 1024);
  const p = m.createStreamParser();
  assert.equal(p.feed(big).count, 0);
  const bytes = new TextEncoder().encode(big);
  for (let i = 0; i < bytes.length; i += 65536) assert.equal(p.feed(bytes.subarray(i, i + 65536)).count, 0);
  assert.equal(p.feed('\n1,2\n').count, 1);
  assert.equal(p.rejectedCount, 1);
  assert.equal(p.rejected[0].code, 'LINE_TOO_LONG');
  assert.equal(p.rejected[0].line, 1);
  assert.ok(p.rejected[0].message.length < 200);
  parserStillWorks(p);
  // As a calibration document: under the 16 MiB cap, read and found malformed.
  throwsCode(() => calibrationFromJSON('{' + ' '.repeat(10 * 1024 * 1024)), 'PARSE_ERROR');
  stillWorks();
});

test('bad input: binary garbage', () => {
  let k = 12345;
  const junk = new Uint8Array(100_000).map(() => ((k = (Math.imul(k, 1103515245) + 12345) >>> 0) >>> 24));
  const p = m.createStreamParser({ maxRejectsKept: 50 });
  for (let i = 0; i < junk.length; i += 777) {
    const b = p.feed(junk.subarray(i, i + 777));
    for (let j = 0; j < b.count; j++) assert.ok(Number.isFinite(b.x[j]) && Number.isFinite(b.y[j]));
  }
  p.feed(new Uint8Array([0, 0, 0xff, 10]));
  assert.ok(p.rejectedCount > 0);
  assert.ok(p.rejected.length <= 50);
  for (const r of p.rejected) {
    assert.ok(['PARSE_ERROR', 'LINE_TOO_LONG'].includes(r.code), r.code);
    assert.match(r.message, /^[\x20-\x7e]*$/, 'shown escaped');
  }
  parserStillWorks(p);
  throwsCode(() => calibrationFromJSON(junk), 'PARSE_ERROR');
  throwsCode(() => calibrationFromJSON(new Uint8Array(16)), 'PARSE_ERROR');
  // An ArrayBuffer is taken as an already parsed object, not as text.
  throwsCode(() => calibrationFromJSON(junk.buffer), 'SCHEMA_ERROR', /missing required field "schema"/);
  stillWorks();
});

test('bad input: invalid UTF-8', () => {
  const enc = (s) => Uint8Array.from(s, (c) => c.charCodeAt(0));
  const p = m.createStreamParser();
  // Overlong encoding, lone continuation byte, truncated sequence, UTF-16 BOM.
  const b = p.feed(enc('x,y\n\xC0\xAF,1\n1,\x80\n\xE2\x82,3\n\xFF\xFE1,2\n5,6\n'));
  assert.equal(b.count, 1);
  assert.equal(b.x[0], 5);
  assert.equal(b.line[0], 6);
  assert.equal(p.rejectedCount, 4);
  for (const r of p.rejected) {
    assert.equal(r.code, 'PARSE_ERROR');
    assert.match(r.message, /\\x/);
  }
  parserStillWorks(p);
  // Lone surrogates in a JS string are encoded as U+FFFD and rejected the same way.
  const q = m.createStreamParser();
  assert.equal(q.feed('x,y\n\uD800,1\n2,3\n').count, 1);
  assert.equal(q.rejectedCount, 1);
  parserStillWorks(q);
  // Invalid UTF-8 anywhere in a document's bytes: PARSE_ERROR, as in the C API.
  throwsCode(() => calibrationFromJSON(enc('{"schema":"magcal.calibration\xC0","version":1,"K":[[1,0],[0,1]],"b":[0,0]}')), 'PARSE_ERROR', /UTF-8/);
  stillWorks();
});

test('bad input: invalid UTF-8 in an ignored field of a calibration document', () => {
  const bytes = Uint8Array.from('{"schema":"magcal.calibration","version":1,"K":[[1,0],[0,1]],"b":[0,0],"note":"\xC0\xAF"}', (c) => c.charCodeAt(0));
  throwsCode(() => calibrationFromJSON(bytes), 'PARSE_ERROR');
});

test('bad input: a calibration JSON from a future schema version or with missing fields', () => {
  throwsCode(() => calibrationFromJSON(doc({ version: 3 })), 'SCHEMA_ERROR', /version 3 is newer than this library \(2\)/);
  throwsCode(() => calibrationFromJSON(JSON.stringify(doc({ version: 99, extra: {} }))), 'SCHEMA_ERROR', /newer/);
  for (const key of ['schema', 'version', 'K', 'b']) {
    const d = doc({});
    delete d[key];
    throwsCode(() => calibrationFromJSON(d), 'SCHEMA_ERROR', new RegExp(`"${key}"`));
  }
  throwsCode(() => calibrationFromJSON(doc({ schema: 'other' })), 'SCHEMA_ERROR', /schema/);
  throwsCode(() => calibrationFromJSON(doc({ version: 0 })), 'SCHEMA_ERROR', /version/);
  throwsCode(() => calibrationFromJSON(doc({ b: [0] })), 'SCHEMA_ERROR', /b/);
  throwsCode(() => calibrationFromJSON('[1,2]'), 'SCHEMA_ERROR');
  assert.deepEqual(calibrationFromJSON(doc({})).K, [[1, 0], [0, 1]]);
  stillWorks();
});

test('bad input: the parser sample cap', () => {
  const p = m.createStreamParser({ maxSamples: 3 });
  const err = throwsCode(() => p.feed('1,2\n3,4\n5,6\n7,8\n'), 'LIMIT_EXCEEDED', /max_samples|maxSamples|more than/);
  assert.equal(err.details.samples.count, 3);
  p.close();
  stillWorks();
});
