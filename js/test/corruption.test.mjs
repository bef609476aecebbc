// The corrupting channel of tests/core/test_corruption.cpp, through the wasm
// build: every sample the JS parser accepts is one of the samples sent, and
// the line counts add up to the lines received.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createMagcal } from '../src/index.node.js';

const m = await createMagcal();
const enc = new TextEncoder();

/** xorshift64 on BigInt, as the native test's Rng. @param {bigint} seed */
function rng(seed) {
  let s = BigInt.asUintN(64, seed * 0x9E3779B97F4A7C15n + 1n);
  const next = () => {
    s ^= BigInt.asUintN(64, s << 13n); s ^= s >> 7n; s ^= BigInt.asUintN(64, s << 17n);
    return s;
  };
  return {
    below: (/** @type {number} */ n) => Number(next() % BigInt(n)),
    uniform: () => Number(next() >> 11n) / 9007199254740992,
  };
}

/** @param {string} body */
function withChecksum(body) {
  let x = 0;
  for (const c of enc.encode(body)) x ^= c;
  return `${body}*${x.toString(16).toUpperCase().padStart(2, '0')}`;
}

/** @param {ReturnType<typeof rng>} r @param {boolean} checksum @param {Set<string>} sent */
function capture(r, checksum, sent) {
  const lines = ['azimuth_deg,x,y'];
  for (let az = 0; az < 360; az += 45)
    for (let k = 0; k < 24; k++) {
      const x = r.below(8000) - 2500;
      const y = r.below(6000) - 4000 + 0.5 * r.below(2);
      const body = `${az},${x},${y.toFixed(1)}`;
      lines.push(checksum ? withChecksum(body) : body);
      sent.add(`${az},${x},${Number(y.toFixed(1))}`);
    }
  return lines;
}

const NON_NUMBER = 'xq@!$%&?:zZ_';
const insert = (/** @type {string} */ s, /** @type {number} */ at, /** @type {string} */ c) => s.slice(0, at) + c + s.slice(at);

/** @param {ReturnType<typeof rng>} r @param {string} line @param {string} next */
function corruptStructure(r, line, next) {
  switch (r.below(6)) {
    case 0: return { text: line + next, merged: true };
    case 1: return { text: line.slice(0, r.below(line.lastIndexOf(',') + 1)) };
    case 2: return { text: insert(line, r.below(line.length + 1), ['\0', '\x01', '\x1b', '\x7f', '\b', '\v'][r.below(6)]) };
    case 3: return { text: insert(line, 1 + r.below(line.length - 1), NON_NUMBER[r.below(12)]) };
    case 4: {
      const commas = [...line].flatMap((c, i) => (c === ',' ? [i] : []));
      const at = commas[r.below(commas.length)];
      return { text: line.slice(0, at) + line.slice(at + 1) };
    }
    default: return { text: `${line.slice(0, 1 + r.below(line.length - 1))}magcal rig v2 boot ok\r\nmagcal rig v2 ready` };
  }
}

/** @param {ReturnType<typeof rng>} r @param {string} line */
function corruptDigit(r, line) {
  const star = line.indexOf('*');
  const digits = [...line.slice(0, star < 0 ? line.length : star)].flatMap((c, i) => (c >= '0' && c <= '9' ? [i] : []));
  const at = digits[r.below(digits.length)];
  if (r.below(2)) return line.slice(0, at) + line.slice(at + 1);
  let d = r.below(9);
  if (d >= Number(line[at])) d++;
  return line.slice(0, at) + String(d) + line.slice(at + 1);
}

/** @param {number} seed @param {boolean} checksum @param {boolean} digitsOnly */
function run(seed, checksum, digitsOnly) {
  const r = rng(BigInt(seed));
  const sent = new Set();
  const lines = capture(r, checksum, sent);
  let text = `${lines[0]}\r\n`;
  let newlines = 1;
  for (let i = 1; i < lines.length; i++) {
    let out = lines[i];
    if (r.uniform() < 0.15) {
      if (digitsOnly) out = corruptDigit(r, lines[i]);
      else {
        const c = corruptStructure(r, lines[i], i + 1 < lines.length ? lines[i + 1] : lines[i]);
        out = c.text;
        if (c.merged) i++;
      }
    }
    newlines += out.split('\n').length - 1;
    text += out + (r.below(2) ? '\r\n' : '\n');
    newlines++;
  }
  const bytes = enc.encode(text);
  const p = m.createStreamParser();
  const batches = [];
  for (let at = 0; at < bytes.length;) {
    const n = Math.min(1 + r.below(64), bytes.length - at);
    batches.push(p.feed(bytes.subarray(at, at + n)));
    at += n;
  }
  batches.push(p.finish());
  let accepted = 0, misread = 0;
  for (const b of batches)
    for (let i = 0; i < b.count; i++, accepted++) misread += sent.has(`${b.azimuthDeg[i]},${b.x[i]},${b.y[i]}`) ? 0 : 1;
  const c = p.counts;
  const addsUp = c.lines === newlines && c.samples + c.skipped + c.unselected + c.header + c.rejected === c.lines && c.samples === accepted;
  return { accepted, misread, addsUp, batches };
}

test('corrupting channel (wasm): structural corruption over 1000 captures gives 0 misreads', () => {
  let accepted = 0, misread = 0, bad = 0;
  for (let seed = 1; seed <= 1000; seed++) {
    const o = run(seed, false, false);
    accepted += o.accepted, misread += o.misread, bad += o.addsUp ? 0 : 1;
  }
  assert.equal(misread, 0);
  assert.equal(bad, 0);
  assert.ok(accepted > 1000 * 192 * 0.8, `accepted ${accepted}`);
});

test('corrupting channel (wasm): checksummed lines under digit-level corruption give 0 misreads', () => {
  let accepted = 0, misread = 0, bad = 0;
  for (let seed = 1; seed <= 1000; seed++)
    for (const digitsOnly of [true, false]) {
      const o = run(seed, true, digitsOnly);
      accepted += o.accepted, misread += o.misread, bad += o.addsUp ? 0 : 1;
    }
  assert.equal(misread, 0);
  assert.equal(bad, 0);
  assert.ok(accepted > 2000 * 192 * 0.8, `accepted ${accepted}`);
});

test('corrupting channel (wasm): without checksums a changed digit passes (the limit checksums exist for)', () => {
  let misread = 0;
  for (let seed = 1; seed <= 50; seed++) misread += run(seed, false, true).misread;
  assert.ok(misread > 0);
});

test('parser reports what it detected, and the set cap is the core\'s', () => {
  const p = m.createStreamParser();
  p.feed('# rig 4\nx;y;azimuth_deg\n1;2;0\n3;4;0\n1;2;3;4\n');
  assert.deepEqual(p.counts, { lines: 5, samples: 2, skipped: 1, unselected: 0, header: 1, rejected: 1, format: 'csv' });
  assert.equal(p.detected.delimiter, ';');
  assert.equal(p.detected.fields, 3);
  assert.equal(p.detected.azimuth, 2);
  assert.match(p.rejected[0].message, /4 fields where the header \(line 2\) has 3 \(two lines run together\?\)/);
  p.close();
  // m.groupByAzimuth's cap is the core's, magcal::limits::max_sets, and its message the core's: magcal::limits::max_sets.
  const n = 10001;
  const az = Float64Array.from({ length: n }, (_, i) => i);
  const batch = { count: n, x: new Float64Array(n), y: new Float64Array(n), azimuthDeg: az, t: new Float64Array(n), line: az };
  assert.throws(() => m.groupByAzimuth([batch]), (e) => e.code === 'LIMIT_EXCEEDED' && /^line 10000: more than 10000 distinct azimuths \(the cap on sets\)/.test(e.message));
  assert.equal(m.groupByAzimuth([{ ...batch, count: 10000 }]).length, 10000);
  assert.equal(m.limits().maxSets, 10000);
});
