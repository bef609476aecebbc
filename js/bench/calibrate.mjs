// Times one full 8-azimuth calibration in Node (wasm), median of repeated
// runs, for the default and the document configuration.
// Usage: node js/bench/calibrate.mjs [samplesPerTurn=1000] [runs=30]
import { createMagcal } from '../src/index.node.js';

const per = Number(process.argv[2] ?? 1000), runs = Number(process.argv[3] ?? 30);
const m = await createMagcal();
const sets = m.simulate({ seed: 1, samplesPerTurn: per }).sets;
const median = (a) => a.sort((x, y) => x - y)[a.length >> 1];
for (const [name, opts] of [['default (joint, geometric)', {}], ['document (mse, lsq)', { preset: 'document' }], ['mse, direct', { method: 'mse', fit: 'direct' }]]) {
  for (let i = 0; i < 3; i++) m.calibrate(sets, opts); // warm up the JIT tiers
  const t = [];
  for (let i = 0; i < runs; i++) {
    const t0 = performance.now();
    m.calibrate(sets, opts);
    t.push(performance.now() - t0);
  }
  console.log(`8 x ${per} samples, ${name}: median ${median(t).toFixed(3)} ms over ${runs} runs`);
}
