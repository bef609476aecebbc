// apply and the tracker give the same bits in wasm as natively: the same
// fixed inputs as tests/core/test_atan2.cpp (built from integer and IEEE
// arithmetic only, no libm), hashed the same way (FNV-1a over each double's
// little-endian bytes), must give the constants the native test asserts.
// A difference means a libm call or a contraction crept into the loop.
// Also: the batched live refit (addEach) gives the per-sample calls' bits.
import test from 'node:test';
import assert from 'node:assert/strict';
import { createMagcal } from '../src/index.node.js';

const m = await createMagcal();

/** FNV-1a 64 over the bytes of each double (host order: little-endian). */
function fnv1a(arrays, h = 0xcbf29ce484222325n) {
  const mask = (1n << 64n) - 1n;
  // 32-bit halves keep BigInt work per byte small.
  for (const a of arrays) {
    const bytes = new Uint8Array(Float64Array.from(a).buffer);
    for (let i = 0; i < bytes.length; i++) h = ((h ^ BigInt(bytes[i])) * 0x100000001b3n) & mask;
  }
  return h;
}

/** A 32-bit LCG step, as the C++ test's uint32 arithmetic. */
const lcg = (s) => (Math.imul(s, 1103515245) + 12345) >>> 0;

function fixedInput(n) {
  const x = new Float64Array(n), y = new Float64Array(n);
  let s = 12345;
  for (let i = 0; i < n; i++) {
    s = lcg(s);
    const a = (s >>> 8) / 65536 - 128;
    s = lcg(s);
    const b = (s >>> 8) / 65536 - 128;
    const k = i % 16;
    const scale = 2 ** (i % 20);
    x[i] = k === 0 ? 0 : a * scale;
    y[i] = k === 1 ? 0 : k === 2 ? x[i] : k === 3 ? -x[i] : b * scale;
  }
  return { x, y };
}

// The constants asserted by tests/core/test_atan2.cpp.
const APPLY_HASH = '0xa4442d5814ffaa8f';
const TRACKER_HASHES = ['0x052040fd05433e0d', '0x3ad8776608225b09', '0x5c5e24a4630eb56d'];

const hex = (h) => `0x${h.toString(16).padStart(16, '0')}`;

test('apply in wasm gives the native bits (golden hash of tests/core/test_atan2.cpp)', () => {
  const { x, y } = fixedInput(100_000);
  const cal = { K: [[1.25, 0.125], [-0.0625, 0.875]], b: [3.5, -7.25] };
  const r = m.apply(cal, x, y);
  assert.equal(hex(fnv1a([r.x, r.y, r.rollDeg])), APPLY_HASH);
});

test('the tracker in wasm gives the native bits (kalman, smoother, window)', () => {
  const n = 20_000;
  const x = new Float64Array(n), y = new Float64Array(n);
  const c = 0.9996841892832999, s = 0.02513009544333748;
  let u = 1000, v = 0, r = 777;
  for (let i = 0; i < n; i++) {
    r = lcg(r);
    const e1 = (r >>> 8) / 4194304 - 2;
    r = lcg(r);
    const e2 = (r >>> 8) / 4194304 - 2;
    x[i] = u + 0.01 * i + e1 + (i === 5000 ? 400 : 0);
    y[i] = v - 0.02 * i + e2;
    const un = c * u - s * v;
    v = s * u + c * v;
    u = un;
  }
  const cal = { K: [[1, 0], [0, 1]], b: [0, 0] };
  const run = (options) => {
    const t = m.createTracker(cal, options);
    const roll = t.push(x, y);
    const smooth = t.finish();
    t.close();
    return hex(fnv1a([roll, smooth]));
  };
  assert.deepEqual(
    [run({}), run({ smoothLagDeg: 180 }), run({ method: 'window' })],
    TRACKER_HASHES,
  );
});


test('LiveFit.addEach gives the bits of addPoint + fit after each sample', () => {
  const n = 300, x = new Float64Array(n), y = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    x[i] = 1500 + 2000 * Math.cos(0.05 * i) + (i % 7) * 0.25;
    y[i] = -900 + 1600 * Math.sin(0.05 * i) - (i % 5) * 0.5;
  }
  const one = m.createLiveFit(), batch = m.createLiveFit();
  const r = batch.addEach({ x, y }, { method: 'direct' });
  assert.equal(r.centreX.length, n);
  assert.equal(batch.count, n);
  let fitted = 0;
  for (let i = 0; i < n; i++) {
    one.addPoint(x[i], y[i]);
    let f = null;
    try {
      f = one.fit({ method: 'direct' });
    } catch {
      // too few samples yet: addEach gives NaN there
    }
    if (f === null) {
      assert.ok(Number.isNaN(r.centreX[i]) && Number.isNaN(r.angleDeg[i]), `sample ${i}`);
      continue;
    }
    fitted++;
    assert.deepEqual([r.centreX[i], r.centreY[i], r.semiMajor[i], r.semiMinor[i], r.angleDeg[i]], [f.centre[0], f.centre[1], f.semiMajor, f.semiMinor, f.angleDeg], `sample ${i}`);
  }
  assert.ok(fitted >= n - 5, `${fitted} fits`);
  assert.throws(() => batch.addEach({ x, y }, { method: 'geometric' }), /geometric/);
  one.close();
  batch.close();
});

test('apply and tracker.pushInto write into given arrays the numbers they return otherwise', () => {
  const { x, y } = fixedInput(5000);
  const cal = { K: [[1.25, 0.125], [-0.0625, 0.875]], b: [3.5, -7.25] };
  const fresh = m.apply(cal, x, y);
  const out = { x: new Float64Array(5000), y: new Float64Array(5000), rollDeg: new Float64Array(6000) };
  assert.equal(m.apply(cal, x, y, { out }), out);
  assert.deepEqual([out.x, out.y, out.rollDeg.subarray(0, 5000)], [fresh.x, fresh.y, fresh.rollDeg]);
  assert.throws(() => m.apply(cal, x, y, { out: { x: out.x, y: out.y, rollDeg: new Float64Array(10) } }), /options\.out\.rollDeg must be a Float64Array of at least 5000/);
  assert.throws(() => m.apply(cal, x, y, { out: 3 }), /options\.out/);
  const a = m.createTracker(cal), b = m.createTracker(cal);
  const rolls = new Float64Array(5000);
  assert.equal(b.pushInto(x, y, rolls), rolls);
  assert.deepEqual(rolls, a.push(x, y));
  assert.throws(() => b.pushInto(x, y, new Float64Array(3)), /out must be a Float64Array of at least 5000/);
  a.close();
  b.close();
});
