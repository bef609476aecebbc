// Speed of the wasm build in Node, measuring what bench/bench_main.cpp
// measures natively: per-azimuth fits (lsq, direct, taubin, geometric) at
// 100..1,000,000 samples, the full 8-azimuth calibration (default and
// document options), the stream parser in MB/s, apply in samples/s. Each
// row is the median of repeated calls (at least 5, ~0.3 s per row, after a
// warm-up for the JIT tiers). With the native benchmark binary given as the
// first argument or in MAGCAL_NATIVE_BENCH, it runs that too and prints the
// wasm/native time ratio per row.
// Usage: node js/bench/bench.mjs [path/to/magcal_bench] [--quick]
import { spawnSync } from 'node:child_process';
import { createMagcal } from '../src/index.node.js';

const argv = process.argv.slice(2);
const quick = argv.includes('--quick');
// --cpu: this process's CPU time (process.cpuUsage) over batches of calls
// instead of the wall clock per call, for a machine shared with other work;
// the native benchmark then runs with --cpu too (its thread's CPU clock).
const cpu = argv.includes('--cpu');
const nativeBin = argv.find((a) => !a.startsWith('--')) ?? process.env.MAGCAL_NATIVE_BENCH;
const m = await createMagcal();
let sink = 0;

const cpuNow = () => {
  const u = process.cpuUsage();
  return (u.user + u.system) / 1e6;
};

/** Median seconds per call. */
function timeIt(f) {
  const budget = quick ? 0.05 : 0.3;
  for (let i = 0; i < 3; i++) f(); // warm up
  if (cpu) {
    // cpuUsage counts in microseconds: batches of at least 5 ms, the median batch mean.
    const means = [];
    const start = cpuNow();
    while (means.length < 5 || (cpuNow() - start < budget && means.length < 200)) {
      let calls = 0;
      const a = cpuNow();
      let b = a;
      while (b - a < 0.005) {
        f();
        calls++;
        b = cpuNow();
      }
      means.push((b - a) / calls);
    }
    means.sort((x, y) => x - y);
    return means[means.length >> 1];
  }
  const t = [];
  const start = performance.now();
  while (t.length < 5 || ((performance.now() - start) / 1000 < budget && t.length < 2000)) {
    const a = performance.now();
    f();
    t.push((performance.now() - a) / 1000);
  }
  t.sort((x, y) => x - y);
  return t[t.length >> 1];
}

/** @type {{what: string, n: number, sec: number, extra?: string, copy?: number}[]} */
const rows = [];
const row = (what, n, sec, extra, copy) => rows.push({ what, n, sec, extra, copy });

const ellipse = (n) => {
  const s = m.simulate({ seed: 11, azimuthsDeg: [45], samplesPerTurn: n }).sets[0];
  const xy = new Float64Array(2 * n);
  for (let i = 0; i < n; i++) (xy[2 * i] = s.x[i]), (xy[2 * i + 1] = s.y[i]);
  return xy;
};

for (const n of [100, 1000, 10000, 100000, 1000000]) {
  if (quick && n > 10000) break;
  const xy = ellipse(n);
  // Every fit from JS first copies the samples into the wasm heap (one
  // TypedArray.set, a memcpy); timed alone on a same-size array so that the
  // table can show the ratio of the computation itself.
  const dst = new Float64Array(2 * n);
  const copy = timeIt(() => dst.set(xy));
  row('copy the samples into the wasm heap (TypedArray.set)', n, copy);
  for (const method of ['lsq', 'direct', 'taubin', 'geometric']) {
    if (method !== 'geometric') {
      const live = m.createLiveFit();
      row(`magcal ${method} (moments + solve)`, n, timeIt(() => {
        live.clear();
        live.add(xy);
        sink += live.fit({ method }).centre[0];
      }), undefined, copy);
      live.close();
    }
    row(`magcal ${method} (checked, with residuals)`, n, timeIt(() => (sink += m.fitEllipse(xy, { method }).centre[0])), undefined, copy);
  }
}
{
  const xy = ellipse(1000);
  const live = m.createLiveFit();
  live.add(xy);
  const t = timeIt(() => {
    for (let k = 0; k < 1000; k++) {
      live.addPoint(xy[2 * k], xy[2 * k + 1]);
      sink += live.fit({ method: 'direct' }).centre[0];
    }
  });
  row('live refit: add 1 sample + direct refit (per sample)', 1, t / 1000);
  // The same work in one call per block of 1000 samples (addEach).
  const tb = timeIt(() => (sink += live.addEach(xy, { method: 'direct' }).centreX[999]));
  row('live refit, batched: addEach of 1000 samples, direct refit after each (per sample)', 1, tb / 1000);
  live.close();
}
for (const per of [1000, 100000]) {
  if (quick && per > 1000) break;
  const sim = m.simulate({ samplesPerTurn: per, driftPerTurn: 10 });
  const sets = sim.sets.map((s) => ({ azimuthDeg: s.azimuthDeg, x: s.x, y: s.y }));
  const n = 8 * per;
  row('calibrate 8 azimuths, default (joint, geometric, robust)', n, timeIt(() => (sink += m.calibrate(sets).b[0])));
  row('calibrate 8 azimuths, document (mse, lsq)', n, timeIt(() => (sink += m.calibrate(sets, { preset: 'document' }).b[0])));
  // The same capture as CSV text, formatted as the native bench does (%g).
  const g = (v) => (Number.isInteger(v) ? String(v) : String(Number(v.toPrecision(6))));
  let csv = 'azimuth_deg,x,y\n';
  const parts = [csv];
  for (const s of sim.sets) for (let i = 0; i < s.x.length; i++) parts.push(`${g(s.azimuthDeg)},${g(s.x[i])},${g(s.y[i])}\n`);
  csv = parts.join('');
  const bytes = new TextEncoder().encode(csv);
  const tp = timeIt(() => {
    const p = m.createStreamParser();
    let count = 0;
    for (let i = 0; i < bytes.length; i += 65536) count += p.feed(bytes.subarray(i, Math.min(bytes.length, i + 65536))).count;
    count += p.finish().count;
    p.close?.();
    sink += count;
  });
  row(`stream parser, ${(bytes.length / 1e6).toFixed(1)} MB CSV`, n, tp, `${(bytes.length / tp / 1e6).toFixed(0)} MB/s`);
  const cal = m.calibrate(sets);
  const s0 = sim.sets[0];
  row('apply calibration (x, y, roll)', per, timeIt(() => (sink += m.apply(cal, s0.x, s0.y).rollDeg[0])));
  // Into output arrays reused across calls, as the native row does (a fresh
  // result array pays a page fault per 4 KB on first touch).
  const out = { x: new Float64Array(per), y: new Float64Array(per), rollDeg: new Float64Array(per) };
  row('apply calibration (x, y, roll), into reused arrays', per, timeIt(() => (sink += m.apply(cal, s0.x, s0.y, { out }).rollDeg[0])));
  // The tracker: one push of the whole set (the loop runs in wasm), as the
  // native rows push sample by sample in C++.
  const track = (options) =>
    timeIt(() => {
      const t = m.createTracker(cal, options);
      sink += t.push(s0.x, s0.y)[0];
      if (options.smoothLagDeg) sink += t.finish().length;
      t.close();
    });
  row('tracker, kalman (per push)', per, track({}));
  row('tracker, kalman + smoother, lag 180 deg', per, track({ smoothLagDeg: 180 }));
  row('tracker, window', per, track({ method: 'window' }));
  // A running tracker fed a block into a reused array (no construction, no fresh array).
  {
    const t = m.createTracker(cal, {});
    const rolls = new Float64Array(per);
    row('tracker, kalman, block into a running tracker', per, timeIt(() => (sink += t.pushInto(s0.x, s0.y, rolls)[0])));
    t.close();
  }
}

// Native rows from magcal_bench's Markdown table, matched by operation and samples.
/** @type {Map<string, number>} */
const native = new Map();
if (nativeBin) {
  const r = spawnSync(nativeBin, [...(quick ? ['--quick'] : []), ...(cpu ? ['--cpu'] : [])], { encoding: 'utf8', maxBuffer: 1 << 24 });
  if (r.status !== 0) throw new Error(`${nativeBin} failed: ${r.stderr}`);
  for (const line of r.stdout.split('\n')) {
    const c = line.split('|').map((x) => x.trim());
    if (c.length < 5 || !/^\d+$/.test(c[2])) continue;
    const what = c[1].replace(/, [0-9.]+ MB CSV$/, '');
    native.set(`${what}|${c[2]}`, Number(c[3]) / 1e6);
  }
}
const key = (r) => `${r.what.replace(/, [0-9.]+ MB CSV$/, '')}|${r.n}`;
console.log(`wasm (Node ${process.version}) vs native, median time per call${nativeBin ? '' : ' (no native binary given: wasm only)'}`);
console.log('| operation | samples | wasm time (us) | wasm Msamples/s | native time (us) | wasm/native | note |');
console.log('|---|---|---|---|---|---|---|');
for (const r of rows) {
  const nat = native.get(key(r));
  const ratio = nat ? (r.sec / nat).toFixed(2) : '';
  if (nat && r.copy !== undefined) r.extra = `${((r.sec - r.copy) / nat).toFixed(2)} without the copy`;
  console.log(`| ${r.what} | ${r.n} | ${(r.sec * 1e6).toFixed(3)} | ${(r.n / r.sec / 1e6).toFixed(2)} | ${nat ? (nat * 1e6).toFixed(3) : ''} | ${ratio} | ${r.extra ?? ''} |`);
}
if (sink === 12345.678) console.log('');
