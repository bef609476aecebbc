/**
 * magcal simulate: a simulated capture as CSV azimuth_deg,x,y (cli/simulate.cpp).
 * @module magcal/cli/simulate
 */
import { createWriteStream, writeFileSync } from 'node:fs';
import { beginCommand } from './definition.js';
import { UsageError, parseArgs, toDouble, toDoubles, toInt, toU64 } from './args.js';
import { CliError } from './input.js';
import { fmtG } from './format.js';

const SCALARS = {
  noise: 'noise', drift: 'driftPerTurn', coverage: 'coverageDeg', outliers: 'outlierFraction',
  saturation: 'saturation', 'soft-iron-angle': 'softIronAngleDeg', 'non-orthogonality': 'nonOrthogonalityDeg',
  quantisation: 'quantisation', 'rate-variation': 'rollRateVariation', 'start-roll': 'startRollDeg',
  'noise-correlation': 'noiseCorrelation', wobble: 'wobbleDeg', 'pause-fraction': 'pauseFraction',
  distortion: 'distortionDeg', 'temperature-drift': 'temperatureDriftPct', 'xy-skew': 'xySkew',
};
const PAIRS = { 'hard-iron': ['hardIron'], scale: ['scaleX', 'scaleY'], field: ['fieldHorizontal', 'fieldVertical'], axial: ['axialCoupling'] };
/** @param {string[]} argv @param {() => Promise<any>} load */
export async function runSimulate(argv, load) {
  const a = beginCommand('simulate', argv);
  if (!a) return 0;
  if (a.positional.length) throw new UsageError(`unexpected argument '${a.positional[0]}'`);
  const v = (/** @type {string} */ k) => /** @type {string} */ (a.values.get(k));
  /** @type {Record<string, unknown>} */
  const o = {};
  if (a.values.has('seed')) o.seed = toU64('seed', v('seed'));
  if (a.values.has('azimuths')) o.azimuthsDeg = toDoubles('azimuths', v('azimuths'), 1, 100000);
  if (a.values.has('turns')) o.turnsPerAzimuth = toInt('turns', v('turns'), 1, 1000);
  if (a.values.has('samples')) o.samplesPerTurn = toInt('samples', v('samples'), 8, 10000000);
  if (a.values.has('pauses')) o.pausesPerTurn = toInt('pauses', v('pauses'), 0, 100);
  for (const [flag, key] of Object.entries(SCALARS)) if (a.values.has(flag)) o[key] = toDouble(flag, v(flag));
  for (const [flag, keys] of Object.entries(PAIRS)) {
    if (!a.values.has(flag)) continue;
    const p = toDoubles(flag, v(flag), 2, 2);
    if (keys.length === 1) o[keys[0]] = p;
    else [o[keys[0]], o[keys[1]]] = p;
  }
  const m = await load();
  await m.loadSimulator();
  let sim;
  try {
    sim = m.simulate(o);
  } catch (e) {
    throw new UsageError(`invalid simulation options: ${/** @type {Error} */ (e).message}`);
  }
  const path = a.values.get('out');
  const out = path === undefined ? process.stdout : createWriteStream(path);
  const done = new Promise((resolve, reject) => {
    out.on('error', (e) => reject(new CliError(`${path ?? 'stdout'}: cannot write: ${e.message}`)));
    if (path !== undefined) out.on('finish', resolve);
  });
  const lines = ['azimuth_deg,x,y\n'];
  for (const s of sim.sets) {
    const az = fmtG(s.azimuthDeg, 17);
    for (let i = 0; i < s.x.length; i++) lines.push(`${az},${fmtG(s.x[i], 17)},${fmtG(s.y[i], 17)}\n`);
  }
  out.write(lines.join(''));
  if (path !== undefined) {
    out.end();
    await done;
  }
  // The carrier's true roll of each sample, line for line with the capture
  // (cli/simulate.cpp writes the same bytes).
  const truthPath = a.values.get('truth-out');
  if (truthPath !== undefined) {
    const rows = ['azimuth_deg,turn,t_s,true_roll_deg\n'];
    for (const s of sim.sets) {
      const az = fmtG(s.azimuthDeg, 17);
      for (const t of s.turns)
        for (let i = t.first; i < t.first + t.count; i++) rows.push(`${az},${t.turn},${fmtG(s.t[i], 17)},${fmtG(s.trueRollDeg[i], 17)}\n`);
    }
    try {
      writeFileSync(truthPath, rows.join(''));
    } catch (e) {
      throw new CliError(`${truthPath}: cannot write: ${/** @type {Error} */ (e).message}`);
    }
  }
  if (a.flags.has('truth')) {
    const t = sim.truth, g = (/** @type {number} */ x) => fmtG(x, 10);
    process.stderr.write(`true K = [[${g(t.K[0][0])}, ${g(t.K[0][1])}], [${g(t.K[1][0])}, ${g(t.K[1][1])}]]\ntrue b = [${g(t.b[0])}, ${g(t.b[1])}]\n`);
  }
  return 0;
}
