// m.groupByAzimuth (the core's SetGrouper through the wasm): on random
// batches (runs of every length, NaN azimuths, labelled samples, several
// batches) it gives exactly what a sample-by-sample grouping does.
import test from 'node:test';
import assert from 'node:assert/strict';
import { m } from './helpers/setup.js';

/** The plain definition: each sample appended to its set, sets in order of first appearance. */
function reference(batches, labels) {
  const sets = new Map();
  for (const b of batches)
    for (let i = 0; i < b.count; i++) {
      const l = b.label ? b.label[i] : -1;
      const key = l >= 0 ? `#${l}` : Number.isNaN(b.azimuthDeg[i]) ? 0 : b.azimuthDeg[i];
      if (!sets.has(key)) sets.set(key, { azimuthDeg: l >= 0 ? NaN : key, label: l >= 0 ? labels[l] : null, x: [], y: [], line: [] });
      const s = sets.get(key);
      s.x.push(b.x[i]), s.y.push(b.y[i]), s.line.push(b.line[i]);
    }
  return [...sets.values()].map((s) => ({ azimuthDeg: s.azimuthDeg, label: s.label, x: Float64Array.from(s.x), y: Float64Array.from(s.y),
    line: Float64Array.from(s.line), firstLine: s.line[0], lastLine: s.line[s.line.length - 1] }));
}

test('m.groupByAzimuth equals the sample-by-sample grouping on 300 random captures', () => {
  let seed = 7;
  const rnd = () => (seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648;
  let samples = 0;
  for (let t = 0; t < 300; t++) {
    const batches = [];
    let line = 1;
    for (let nb = 1 + Math.floor(rnd() * 4); nb > 0; nb--) {
      const n = Math.floor(rnd() * 50);
      const b = { count: n, x: new Float64Array(n), y: new Float64Array(n), azimuthDeg: new Float64Array(n), line: new Float64Array(n),
        label: rnd() < 0.3 ? new Int32Array(n) : undefined };
      let az = Math.floor(rnd() * 4) * 45;
      for (let i = 0; i < n; i++) {
        if (rnd() < 0.2) az = rnd() < 0.1 ? NaN : Math.floor(rnd() * 4) * 45;
        b.x[i] = rnd(), b.y[i] = rnd(), b.azimuthDeg[i] = az, b.line[i] = line++;
        if (b.label) b.label[i] = rnd() < 0.3 ? Math.floor(rnd() * 2) : -1;
      }
      samples += n;
      batches.push(b);
    }
    const got = m.groupByAzimuth(batches, ['a', 'b']).map((g) => ({ azimuthDeg: g.azimuthDeg, label: g.label, x: g.x, y: g.y, line: g.line, firstLine: g.firstLine, lastLine: g.lastLine }));
    assert.deepEqual(got, reference(batches, ['a', 'b']).filter((s) => s.x.length > 0), `case ${t}`);
  }
  assert.ok(samples > 10000, `${samples} samples`);
});
