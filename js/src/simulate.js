/**
 * The core's seeded simulator: a rolling dual-axis magnetometer with known
 * ground truth, so demos and tests need no device.
 * @module magcal/simulate
 */
import { check, invalid } from './errors.js';
import { limit, mergeOptions } from './validate.js';

/**
 * A 64-bit seed travels as a decimal string (a JS number holds only 53 bits).
 * @param {unknown} seed
 * @returns {string}
 */
function seedString(seed) {
  if (typeof seed === 'bigint' && seed >= 0n && seed < 1n << 64n) return seed.toString();
  if (typeof seed === 'number' && Number.isSafeInteger(seed) && seed >= 0) return String(seed);
  if (typeof seed === 'string' && /^[0-9]{1,20}$/.test(seed) && BigInt(seed) < 1n << 64n) return BigInt(seed).toString();
  return invalid(`options.seed must be a non-negative integer below 2^64 (number, bigint or decimal string), got ${String(seed)}`);
}

/**
 * @param {any} mod Embind module
 * @param {(fn: () => any) => any} call guarded caller
 * @param {unknown} options
 */
export function simulateWith(mod, call, options) {
  const defaults = mod.defaultSimOptions();
  const raw = options && typeof options === 'object' ? /** @type {Record<string, unknown>} */ (options) : undefined;
  const seed = seedString(raw && raw.seed !== undefined ? raw.seed : defaults.seed);
  const rest = raw ? { ...raw } : options;
  if (rest && typeof rest === 'object') delete rest.seed;
  const o = mergeOptions(rest, { ...defaults, seed: 0 }, 'options');
  o.seed = seed;
  for (const k of ['hardIron', 'axialCoupling'])
    if (o[k].length !== 2) invalid(`options.${k} must hold 2 numbers`);
  for (const k of ['turnsPerAzimuth', 'samplesPerTurn', 'pausesPerTurn'])
    if (!Number.isInteger(o[k])) invalid(`options.${k} must be an integer, got ${o[k]}`);
  limit(o.azimuthsDeg.length * Math.max(o.turnsPerAzimuth, 0) * Math.max(o.samplesPerTurn, 0));
  const sim = check(call(() => mod.simulate(o))).simulation;
  return {
    truth: sim.truth,
    sets: sim.sets.map((/** @type {any} */ s) => {
      const n = s.xy.length / 2;
      const x = new Float64Array(n), y = new Float64Array(n);
      for (let i = 0; i < n; i++) {
        x[i] = s.xy[2 * i];
        y[i] = s.xy[2 * i + 1];
      }
      return { azimuthDeg: s.azimuthDeg, x, y, t: s.t, trueRollDeg: s.trueRollDeg, turns: s.turns, trueRadius: s.trueRadius };
    }),
  };
}
