// The same pipeline as bench/peer_opencv.py, written by a Node user with the
// wasm package: read the CSV, the package's stream parser, groupByAzimuth,
// calibrate (default and the document preset). Median of N runs in one
// process after a warm-up, per stage.
// Usage: node bench/peer_node.mjs CAPTURE.csv [--repeat N] [--cpu]
// (--cpu: this process's CPU time instead of the wall clock)
import { readFileSync } from 'node:fs';
import { createMagcal, groupByAzimuth } from '../js/src/index.node.js';

const argv = process.argv.slice(2);
const path = argv[0];
if (!path) {
  console.error('usage: node bench/peer_node.mjs CAPTURE.csv [--repeat N]');
  process.exit(2);
}
const ri = argv.indexOf('--repeat');
const repeat = ri >= 0 ? Number(argv[ri + 1]) : 5;
const m = await createMagcal();
const cpuNow = () => {
  const u = process.cpuUsage();
  return (u.user + u.system) / 1e3;
};
const now = argv.includes('--cpu') ? cpuNow : () => performance.now();

const median = (v) => [...v].sort((a, b) => a - b)[v.length >> 1];
/** @type {Record<string, number[]>} */
const times = { read: [], parse: [], group: [], 'calibrate default': [], 'calibrate document': [], 'total default': [] };
let result;
for (let i = 0; i <= repeat; i++) {
  const t0 = now();
  const bytes = readFileSync(path);
  const t1 = now();
  const p = m.createStreamParser();
  const batches = [];
  for (let o = 0; o < bytes.length; o += 1 << 20) {
    const b = p.feed(bytes.subarray(o, Math.min(bytes.length, o + (1 << 20))));
    if (b.count) batches.push(b);
  }
  const last = p.finish();
  if (last.count) batches.push(last);
  const counts = p.counts;
  p.close?.();
  const t2 = now();
  const sets = groupByAzimuth(batches);
  const t3 = now();
  const cal = m.calibrate(sets, undefined, counts);
  const t4 = now();
  const doc = m.calibrate(sets, { preset: 'document' }, counts);
  const t5 = now();
  result = { sets: sets.length, samples: counts.samples, b: cal.b, bDocument: doc.b };
  if (i === 0) continue; // warm-up (JIT tiers, wasm compilation)
  times.read.push(t1 - t0);
  times.parse.push(t2 - t1);
  times.group.push(t3 - t2);
  times['calibrate default'].push(t4 - t3);
  times['calibrate document'].push(t5 - t4);
  times['total default'].push(t4 - t0);
}
for (const [k, v] of Object.entries(times)) console.log(`node+wasm ${k}: ${median(v).toFixed(1)} ms`);
console.log(`node+wasm: ${result.sets} azimuths, ${result.samples} samples; b = ${JSON.stringify(result.b)}, document b = ${JSON.stringify(result.bDocument)}`);
