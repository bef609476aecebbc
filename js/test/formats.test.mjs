// The line formats devices print, azimuth labels, turns and row/time
// selection, through the wasm parser: each against the same samples in CSV.
import test from 'node:test';
import assert from 'node:assert/strict';
import { calibrationToJSON, calibrationFromJSON } from '../src/index.node.js';
import { m, throwsCode } from './helpers/setup.js';

const LABELS = ['north', 'ne', 'east', 'se', 'south', 'sw', 'west', 'nw'];
// Eight azimuths, one turn each, starting at roll 0: the concatenation rolls continuously.
const sim = m.simulate({ seed: 5, startRollDeg: 0 });

function parse(text, options) {
  const p = m.createStreamParser(options);
  const bytes = new TextEncoder().encode(text);
  const batches = [];
  for (let i = 0; i < bytes.length; i += 777) batches.push(p.feed(bytes.subarray(i, i + 777)));
  batches.push(p.finish());
  const c = p.counts;
  assert.equal(c.samples + c.skipped + c.unselected + c.header + c.rejected, c.lines);
  return { batches, counts: c, detected: p.detected, labels: p.labels, rejected: p.rejected };
}

function lines(fn) {
  let s = '';
  sim.sets.forEach((set, k) => { for (let i = 0; i < set.x.length; i++) s += fn(set, k, set.x[i], set.y[i]) + '\n'; });
  return s;
}

const same = (a, b) => {
  assert.deepEqual(a.K, b.K);
  assert.deepEqual(a.b, b.b);
};

test('Raw:, key-value and labelled logs calibrate to the same K and b as CSV', () => {
  const csv = parse('azimuth,x,y\n' + lines((s, k, x, y) => `${s.azimuthDeg},${x},${y}`));
  const kv = parse(lines((s, k, x, y) => `az: ${s.azimuthDeg} mx: ${x} my: ${y}`));
  const lab = parse('azimuth,x,y\n' + lines((s, k, x, y) => `${LABELS[k]},${x},${y}`));
  const raw = parse('Uni:0.1,0,0,0,0,0,1,2,3\n' + lines((s, k, x, y) => `Raw:1,2,3,4,5,6,${x},${y},7`));
  const flat = parse('x,y\n' + lines((s, k, x, y) => `${x},${y}`));
  assert.equal(kv.detected.format, 'keyvalue');
  assert.equal(raw.detected.format, 'raw');
  assert.equal(csv.detected.format, 'csv');
  assert.equal(raw.detected.deviceLines, 1);
  assert.equal(lab.detected.labelled, true);
  assert.deepEqual(lab.labels, LABELS);
  for (const r of [csv, kv, lab, raw]) assert.equal(r.counts.rejected, 0);

  const cal = m.calibrate(m.groupByAzimuth(csv.batches), {}, csv.counts);
  same(m.calibrate(m.groupByAzimuth(kv.batches), {}, kv.counts), cal);

  const sets = m.groupByAzimuth(lab.batches, lab.labels);
  assert.equal(sets.length, 8);
  assert.ok(Number.isNaN(sets[2].azimuthDeg));
  assert.equal(sets[2].label, 'east');
  const labelled = m.calibrate(sets, {}, lab.counts);
  same(labelled, m.calibrate(m.groupByAzimuth(csv.batches), { bias: 'mean' }, csv.counts));
  const a = labelled.report.azimuths[2];
  assert.equal(a.label, 'east');
  assert.deepEqual(a.rows, [2 + 2 * 360, 1 + 3 * 360]);
  assert.ok(Number.isNaN(a.azimuthDeg));
  assert.ok(labelled.report.quality.reasons.some((r) => r.includes('azimuth angles unknown')));
  // The document carries label and rows, and reads back.
  const doc = JSON.parse(calibrationToJSON(labelled));
  assert.equal(doc.report.azimuths[2].label, 'east');
  assert.equal(doc.report.azimuths[2].azimuth_deg, null);
  assert.deepEqual(calibrationFromJSON(doc).report.azimuths[2].rows, a.rows);
  throwsCode(() => m.calibrate(sets, { bias: 'harmonic' }), 'INVALID_ARGUMENT');

  // Raw: has no azimuth: the turns of the same samples as plain x,y.
  const rawCal = m.calibrate(m.splitTurns(raw.batches), {}, raw.counts);
  same(rawCal, m.calibrate(m.splitTurns(flat.batches), {}, flat.counts));
  // The report says how the lines were read, in the document and the text.
  assert.equal(raw.counts.format, 'raw');
  assert.equal(rawCal.report.input.format, 'raw');
  assert.match(rawCal.report.text, /^input: \d+ lines: .* rejected \(raw lines\)\n/);
  assert.equal(JSON.parse(calibrationToJSON(rawCal)).report.input.format, 'raw');
  assert.equal(calibrationFromJSON(calibrationToJSON(rawCal)).report.input.format, 'raw');
  assert.equal(cal.report.input.format, 'csv');
  assert.doesNotMatch(cal.report.text, /csv lines/);
  assert.equal(m.calibrate(m.groupByAzimuth(csv.batches), {}, { ...csv.counts, format: undefined }).report.input.format, null);
  // mz as y, by name.
  const z = parse('Raw:1,2,3,4,5,6,7,8,9\n', { y: 'mz' });
  assert.equal(z.batches[0].y[0] ?? z.batches[1].y[0], 9);
});

function heldOutRms(cal) {
  // As eval/ scores it: 8 other azimuths, 3 turns each, turns 2.. scored, one fixed offset removed.
  const held = m.simulate({ seed: 11 + 7777, azimuthsDeg: [0, 1, 2, 3, 4, 5, 6, 7].map((k) => 22.5 + 45 * k), turnsPerAzimuth: 3 });
  const err = [];
  for (const s of held.sets) {
    const r = m.apply(cal, s.x, s.y).rollDeg;
    for (let i = s.turns[1].first; i < s.x.length; i++) {
      let d = r[i] - s.trueRollDeg[i];
      d = ((d + 180) % 360 + 360) % 360 - 180;
      err.push(d);
    }
  }
  let sx = 0, sy = 0;
  for (const e of err) sx += Math.cos(e * Math.PI / 180), sy += Math.sin(e * Math.PI / 180);
  const off = Math.atan2(sy, sx) * 180 / Math.PI;
  let ss = 0;
  for (const e of err) { let d = e - off; d = ((d + 180) % 360 + 360) % 360 - 180; ss += d * d; }
  return Math.sqrt(ss / err.length);
}

test('an unlabelled continuous log with splitTurns is within 10% of the labelled held-out roll error', () => {
  const s11 = m.simulate({ seed: 11, startRollDeg: 0 });
  let text = 'x,y\n';
  for (const s of s11.sets) for (let i = 0; i < s.x.length; i++) text += `${s.x[i]},${s.y[i]}\n`;
  const r = parse(text);
  const turns = m.splitTurns(r.batches);
  assert.ok(turns.length >= 7 && turns.length <= 8, `${turns.length} turns`);
  assert.equal(turns[0].label, 'turn 1');
  assert.equal(turns[0].firstLine, 2);
  const cal = m.calibrate(turns, {}, r.counts);
  assert.equal(cal.report.azimuths[0].label, 'turn 1');
  const labelled = m.calibrate(s11.sets.map((s) => ({ azimuthDeg: s.azimuthDeg, x: s.x, y: s.y })));
  const eT = heldOutRms(cal), eL = heldOutRms(labelled);
  console.log(`held-out roll error RMS: labelled ${eL.toFixed(4)} deg, splitTurns ${eT.toFixed(4)} deg (${turns.length} turns)`);
  assert.ok(eT <= 1.1 * eL, `${eT} vs ${eL}`);
});

test('several rotation planes: NOT_ELLIPSE naming the rows, and the suggested --rows works', () => {
  const a = m.simulate({ seed: 21, startRollDeg: 0, azimuthsDeg: [0, 90, 180, 270] });
  const b = m.simulate({ seed: 22, startRollDeg: 0, azimuthsDeg: [0, 90, 180, 270], scaleX: 0.5, scaleY: 1, softIronAngleDeg: -40, hardIron: [-2500, 2500] });
  let text = 'x,y\n';
  for (const sim of [a, b]) for (const s of sim.sets) for (let i = 0; i < s.x.length; i++) text += `${s.x[i]},${s.y[i]}\n`;
  const r = parse(text);
  let msg = '';
  try { m.splitTurns(r.batches); } catch (e) { assert.equal(e.code, 'NOT_ELLIPSE'); msg = e.message; }
  assert.match(msg, /the fit breaks down at rows \d+\.\.\d+/);
  const [, first, last] = msg.match(/--rows (\d+):(\d+)/).map(Number);
  assert.ok(first >= 2 && last <= 1441 && last - first > 1000, msg);
  const sel = parse(text, { rows: [first, last] });
  assert.equal(sel.batches.find((x) => x.count > 0).line[0], first);
  assert.equal(sel.counts.samples, last - first + 1);
  assert.ok(m.splitTurns(sel.batches).length >= 2);
});

test('rows and timeRange select; corrupted lines are rejected with line numbers', () => {
  let text = 't,x,y\n';
  for (let i = 0; i < 20; i++) text += `${0.5 * i},${100 + i},${-i}\n`;
  const t = parse(text, { timeRange: [2, 3] });
  assert.equal(t.counts.samples, 3);
  assert.equal(t.detected.unselected, 17);
  assert.equal(t.counts.unselected, 17);  // their own count, not blank or comment lines
  assert.equal(t.counts.skipped, 0);
  const rows = parse(text, { rows: [5, null] });
  assert.equal(rows.counts.samples, 17);
  assert.equal(rows.counts.unselected, 3);
  throwsCode(() => m.createStreamParser({ rows: [9, 3] }), 'INVALID_ARGUMENT');
  throwsCode(() => m.createStreamParser({ rows: [0, 3] }), 'INVALID_ARGUMENT');
  throwsCode(() => m.createStreamParser({ format: 'nmea' }), 'INVALID_ARGUMENT');
  throwsCode(() => parse('x,y\n1,2\n', { timeRange: [0, 1] }), 'INVALID_ARGUMENT');

  const raw = parse('Raw:1,2,3,4,5,6,7,8,9\nRaw:1,2,3,4,5,6,7,8\nRaw:1,2,3,4,5,6,x,8,9\nmx: 1 my: 2\n');
  assert.deepEqual(raw.rejected.map((r) => r.line), [2, 3, 4]);
  assert.match(raw.rejected[0].message, /8 fields in a 'Raw:' line/);
  const kv = parse('mx: 1 my: 2\nmx: 1 my: 2 mz: 3\nmx: 1 my: two\nx=1,y=2\n');
  assert.deepEqual(kv.rejected.map((r) => r.line), [2, 3, 4]);
  assert.match(kv.rejected[0].message, /other keys than line 1/);
  const lab = parse('azimuth,x,y\nnorth,1,2\n,3,4\nsouth,5\n');
  assert.deepEqual(lab.rejected.map((r) => r.line), [3, 4]);
  const csv = parse('Raw:1,2,3,4,5,6,7,8,9\n1,2\n', { format: 'csv' });
  assert.deepEqual(csv.rejected.map((r) => r.line), [1]);
});
