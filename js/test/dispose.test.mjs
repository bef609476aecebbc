// Disposal that forgives: close() and [Symbol.dispose] on every object that
// owns wasm memory, and a FinalizationRegistry that frees forgotten ones.
import test from 'node:test';
import assert from 'node:assert/strict';
import v8 from 'node:v8';
import vm from 'node:vm';
import { MagcalError } from '../src/index.node.js';
import { CaptureSession } from '../src/capture/index.js';
import { finalizedCount } from '../src/dispose.js';
import { m, sim } from './helpers/setup.js';

// gc() without a command-line flag, so `node --test` runs this file as is.
v8.setFlagsFromString('--expose-gc');
const gc = vm.runInNewContext('gc');
const tick = () => new Promise((r) => setImmediate(r));
/** Collects and lets the finalizers run (they are queued as tasks). */
async function collect() {
  for (let i = 0; i < 3; i++) {
    gc();
    await tick();
  }
}

const dispose = Symbol.dispose ?? Symbol.for('Symbol.dispose');
const closedError = (e) => e instanceof MagcalError && e.code === 'INVALID_ARGUMENT' && /closed|finished/.test(e.message);
const cal = m.calibrate(sim.sets);
const { x, y } = sim.sets[0];
const MB = 1024 * 1024;

test('Symbol.dispose is the runtime\'s (Node 20 has it)', () => {
  assert.equal(typeof Symbol.dispose, 'symbol');
  assert.equal(typeof m.createTracker(cal)[dispose], 'function');
});

test('[Symbol.dispose] closes trackers, live fits, parsers and sessions; close() twice is fine', () => {
  const t = m.createTracker(cal, { smoothLagDeg: 180 });
  assert.equal(t.push(x, y).length, x.length);
  t[dispose]();
  assert.throws(() => t.push(x, y), closedError);
  t.close();
  t[dispose]();

  const f = m.createLiveFit();
  f.add({ x, y });
  assert.equal(f.count, x.length);
  f[dispose]();
  assert.throws(() => f.count, closedError);
  f.close();

  const p = m.createStreamParser();
  assert.equal(p.feed('0,1,2\n0,3,4\n').count, 2);
  p[dispose]();
  assert.throws(() => p.feed('0,1,2\n'), closedError);
  p.close();

  const s = new CaptureSession(m);
  s.addSamples({ x, y });
  assert.equal(s.samples(0).x.length, x.length);
  const live = [...s.sets.values()].map((set) => set.live);
  assert.equal(live[0].count, x.length);
  s[dispose]();
  for (const f of live) assert.throws(() => f.count, closedError);
  s.close();
});

test('10,000 smoothing trackers never closed: the wasm heap stays bounded', { timeout: 120_000 }, async () => {
  await collect();
  const start = m.heapBytes;
  const finalizedBefore = finalizedCount();
  const batch = 250;
  let peak = start;
  for (let made = 0; made < 10_000; made += batch) {
    for (let i = 0; i < batch; i++) {
      // 360 samples each: the smoother's history holds them (about 140 KB a tracker).
      const t = m.createTracker(cal, { smoothLagDeg: 180 });
      t.push(x, y);
    }
    await collect();
    peak = Math.max(peak, m.heapBytes);
  }
  await collect();
  const freed = finalizedCount() - finalizedBefore;
  console.log(`# heap ${start / MB} MB -> peak ${peak / MB} MB over 10,000 forgotten trackers; ${freed} freed by the registry`);
  // Kept alive, 10,000 would need about 1.4 GB (past the 1 GB cap: OUT_OF_MEMORY).
  assert.ok(peak <= start + 96 * MB, `heap grew from ${start / MB} to ${peak / MB} MB`);
  assert.ok(freed >= 9_000, `only ${freed} of 10,000 trackers were finalized`);
  // The instance still works.
  assert.equal(m.calibrate(sim.sets).b[0], cal.b[0]);
});

test('control: the same trackers kept reachable do grow the heap (the measure can fail)', async () => {
  await collect();
  const start = m.heapBytes;
  const kept = [];
  for (let i = 0; i < 600; i++) {
    const t = m.createTracker(cal, { smoothLagDeg: 180 });
    t.push(x, y);
    kept.push(t);
  }
  const grown = m.heapBytes - start;
  for (const t of kept) t.close();
  assert.ok(grown >= 40 * MB, `600 live trackers grew the heap by only ${grown / MB} MB`);
});

test('forgotten live fits are freed by the registry', async () => {
  const before = finalizedCount();
  for (let i = 0; i < 200; i++) m.createLiveFit().add({ x, y });
  await collect();
  assert.ok(finalizedCount() - before >= 180, `${finalizedCount() - before} of 200 finalized`);
});

test('forgotten parsers holding 1 MB partial lines: the heap stays bounded', async () => {
  await collect();
  const start = m.heapBytes;
  const partial = new Uint8Array(1 << 20).fill(0x31); // '1' x 1 MiB, no newline: the parser buffers it
  for (let i = 0; i < 300; i++) {
    m.createStreamParser({ maxLineLength: 1 << 21 }).feed(partial);
    if (i % 25 === 24) await collect();
  }
  await collect();
  const grown = m.heapBytes - start;
  // Kept, 300 parsers would hold 300 MB of line buffers.
  assert.ok(grown <= 64 * MB, `heap grew by ${grown / MB} MB`);
});
