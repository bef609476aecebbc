import test from 'node:test';
import assert from 'node:assert/strict';
import { m, sim, throwsCode } from './helpers/setup.js';

/** A seeded PRNG for reproducible random splits (mulberry32). */
function rng(seed) {
  return () => {
    seed = (seed + 0x6d2b79f5) | 0;
    let t = Math.imul(seed ^ (seed >>> 15), 1 | seed);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

function csv() {
  let s = '\ufeff# capture\r\nazimuth_deg,x,y\r\n';
  for (const set of sim.sets.slice(0, 3)) for (let i = 0; i < 50; i++) s += `${set.azimuthDeg},${set.x[i]},${set.y[i]}\r\n`;
  s += 'garbage here\n\n0,1e999,2\n45,7,8';
  return new TextEncoder().encode(s);
}

function parseAll(bytes, cut) {
  const p = m.createStreamParser();
  const batches = [];
  let at = 0;
  for (const n of cut) {
    batches.push(p.feed(bytes.subarray(at, at + n)));
    at += n;
  }
  batches.push(p.feed(bytes.subarray(at)));
  batches.push(p.finish());
  return { sets: m.groupByAzimuth(batches), rejected: p.rejected, count: p.rejectedCount, lines: p.lines, header: p.header };
}

test('random chunk splits give the same samples and rejects as one feed', () => {
  const bytes = csv();
  const whole = parseAll(bytes, []);
  assert.equal(whole.sets.length, 3);
  assert.deepEqual(whole.sets.map((s) => s.x.length), [50, 51, 50]);
  assert.deepEqual(whole.header, ['azimuth_deg', 'x', 'y']);
  assert.ok(whole.count >= 1 && whole.rejected.some((r) => r.line === 153), JSON.stringify(whole.rejected));
  const rand = rng(42);
  for (let trial = 0; trial < 200; trial++) {
    const cut = [];
    let left = bytes.length;
    while (left > 0) {
      const n = Math.min(left, Math.floor(rand() * (trial % 2 ? 8 : 300)));
      cut.push(n);
      left -= n;
    }
    assert.deepEqual(parseAll(bytes, cut), whole, `trial ${trial}`);
  }
  const oneByOne = parseAll(bytes, Array(bytes.length).fill(1));
  assert.deepEqual(oneByOne, whole);
});

test('rejected lines carry line numbers and codes; samples keep theirs', () => {
  const p = m.createStreamParser();
  const b = p.feed('x,y\n1,2\nnope\n3,4\n');
  assert.deepEqual(Array.from(b.line), [2, 4]);
  assert.ok(Number.isNaN(b.azimuthDeg[0]));
  p.finish();
  assert.equal(p.rejectedCount, 1);
  assert.equal(p.rejected[0].line, 3);
  assert.equal(p.rejected[0].code, 'PARSE_ERROR');
  throwsCode(() => p.feed('1,2\n'), 'INVALID_ARGUMENT', /finished/);
});

test('a device banner before a serial stream is a stray line, not a header', () => {
  const p = m.createStreamParser();
  const a = p.feed('boot ok\r\nt,x');
  const b = p.feed(',y\r\n0.01,1500,-900\r\n0.02,1510,-880\r\n');
  p.finish();
  assert.equal(a.count + b.count, 2);
  assert.deepEqual(Array.from(b.x), [1500, 1510]);
  assert.deepEqual(Array.from(b.t), [0.01, 0.02]);
  assert.equal(p.rejectedCount, 1);
  assert.equal(p.rejected[0].line, 1);
  assert.match(p.rejected[0].message, /a device banner\?\): 'boot ok'/);
});

test('a line past maxLineLength is rejected as LINE_TOO_LONG, not buffered', () => {
  const p = m.createStreamParser({ maxLineLength: 64 });
  p.feed('1,2\n');
  for (let i = 0; i < 100; i++) p.feed('9'.repeat(100_000));
  const b = p.feed('\n3,4\n');
  assert.deepEqual(Array.from(b.x), [3]);
  p.finish();
  assert.equal(p.rejected[0].code, 'LINE_TOO_LONG');
  assert.equal(p.rejected[0].line, 2);
});

test('binary garbage and invalid UTF-8 are rejected lines, never a crash', () => {
  // A first valid line fixes delimiter and columns (the core detects them
  // from the first line), then garbage follows.
  const p = m.createStreamParser();
  assert.equal(p.feed('1,2\n').count, 1);
  const junk = new Uint8Array(20000);
  const r = rng(7);
  for (let i = 0; i < junk.length; i++) junk[i] = Math.floor(r() * 256);
  p.feed(junk);
  p.feed(new Uint8Array([0xc3, 0x28, 0x0a, 0xff, 0xfe, 0x0a]));
  const b = p.feed('\n1,2\n5,6\n');
  assert.ok(b.count >= 1);
  p.finish();
  assert.ok(p.rejectedCount > 0);
  for (const x of p.rejected) assert.equal(typeof x.message, 'string');
});

test('maxSamples is a hard cap: LIMIT_EXCEEDED with the samples parsed so far', () => {
  const p = m.createStreamParser({ maxSamples: 3 });
  const err = throwsCode(() => p.feed('1,2\n3,4\n5,6\n7,8\n9,10\n'), 'LIMIT_EXCEEDED');
  assert.ok(err.details.samples.count <= 3);
  p.close();
  p.close();
});

test('columns by name and index, explicit delimiter, strings and ArrayBuffers', () => {
  const p = m.createStreamParser({ x: 'mx', y: 'my', azimuth: 'heading' });
  const b = p.feed(new TextEncoder().encode('t;heading;my;mx\n0;90;2;1\n').buffer);
  assert.deepEqual([b.x[0], b.y[0], b.azimuthDeg[0]], [1, 2, 90]);
  p.close();
  const q = m.createStreamParser({ x: 2, y: 1, delimiter: '|' });
  const c = q.feed('5|6|7\n');
  q.finish();
  assert.deepEqual([c.x[0], c.y[0]], [7, 6]);
});

test('m.groupByAzimuth (the core\'s SetGrouper): interleaved azimuths, labels, NaN and -0 across batches group as one sample at a time would', () => {
  const r = rng(77);
  const azPool = [0, -0, 45, 90.5, NaN, 180, 1e-9];
  const batches = [];
  let line = 1;
  for (let b = 0; b < 6; b++) {
    const n = 1 + Math.floor(r() * 400);
    const x = new Float64Array(n), y = new Float64Array(n), az = new Float64Array(n), ln = new Float64Array(n), label = new Int32Array(n);
    let cur = azPool[Math.floor(r() * azPool.length)], curLabel = -1;
    for (let i = 0; i < n; i++) {
      if (r() < 0.1) cur = azPool[Math.floor(r() * azPool.length)];
      if (r() < 0.05) curLabel = r() < 0.5 ? -1 : Math.floor(r() * 3);
      x[i] = r() * 100, y[i] = r() * 100, az[i] = curLabel >= 0 ? NaN : cur, ln[i] = line++, label[i] = curLabel;
    }
    batches.push({ count: n, x, y, azimuthDeg: az, line: ln, label });
  }
  // The reference: one key per sample, sets in order of first appearance.
  const order = [], members = new Map();
  for (const b of batches)
    for (let i = 0; i < b.count; i++) {
      const key = b.label[i] >= 0 ? `#${b.label[i]}` : Number.isNaN(b.azimuthDeg[i]) ? 0 : b.azimuthDeg[i] === 0 ? 0 : b.azimuthDeg[i];
      if (!members.has(key)) members.set(key, []), order.push(key);
      members.get(key).push([b.x[i], b.y[i], b.line[i]]);
    }
  const sets = m.groupByAzimuth(batches, ['a', 'b', 'c']);
  assert.equal(sets.length, order.length);
  sets.forEach((s, k) => {
    const want = members.get(order[k]);
    const key = order[k];
    if (typeof key === 'string') assert.equal(s.label, ['a', 'b', 'c'][Number(key.slice(1))]);
    else assert.ok(Object.is(s.azimuthDeg, key) || s.azimuthDeg === key);
    assert.deepEqual([...s.line], want.map((w) => w[2]));
    assert.deepEqual([...s.x], want.map((w) => w[0]));
    assert.equal(s.firstLine, want[0][2]);
    assert.equal(s.lastLine, want.at(-1)[2]);
  });
});
