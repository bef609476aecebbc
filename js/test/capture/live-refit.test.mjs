// Live refit at 1 kHz (issue 7 item 4): the session refits after every
// sample while a recording replays in real time, and drops nothing.
// Throughput is printed (samples/s), never asserted: timings vary by machine.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { CaptureSession, replayCsv } from '../../src/capture/index.js';
import { m } from './fixtures.js';

const big = m.simulate({ seed: 9, samplesPerTurn: 1000, turnsPerAzimuth: 2, azimuthsDeg: [0, 45] });

test('refit after every sample: maximum throughput', () => {
  const s = new CaptureSession(m, { azimuthsDeg: [0, 45] });
  const set = big.sets[0];
  const t0 = performance.now();
  for (let i = 0; i < set.x.length; i++) s.addSample(set.x[i], set.y[i], set.t[i]);
  const dt = (performance.now() - t0) / 1000;
  const sets = s.sets.get(0);
  assert.equal(sets.count, 2000);
  assert.equal(sets.refitAttempts, 2000 - 5, 'a refit after every sample from the 6th on');
  console.log(`# live refit, one sample per call, refit every sample: ${(set.x.length / dt).toFixed(0)} samples/s (${((dt / set.x.length) * 1e6).toFixed(1)} us/sample, coverage at most every 100 ms)`);
  s.close();
});

test('1 kHz replay of a recorded CSV: every sample in, refit after each one', async () => {
  const lines = ['t,x,y'];
  const set = big.sets[1];
  const n = 3000;
  for (let i = 0; i < n; i++) lines.push(`${(i / 1000).toFixed(3)},${set.x[i % set.x.length]},${set.y[i % set.x.length]}`);
  const s = new CaptureSession(m, { azimuthsDeg: [45] });
  const r = await replayCsv(lines.join('\n'), s);
  const a = s.sets.get(45);
  assert.equal(r.samples, n);
  assert.equal(a.count, n, 'no sample dropped');
  assert.ok(a.refitAttempts >= n - 5, `${a.refitAttempts} refits for ${n} samples`);
  console.log(`# 1 kHz replay: ${n} samples in ${r.seconds.toFixed(2)} s (${r.samplesPerSecond.toFixed(0)} samples/s delivered, ${r.batches} batches, worst lag ${r.maxLateMs.toFixed(1)} ms), ${a.refitAttempts} refits (${a.refits} gave an ellipse)`);
  s.close();
});
