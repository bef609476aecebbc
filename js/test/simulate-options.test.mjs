// The simulator's systematic departures (coloured noise, wobble, pauses,
// distortion, temperature drift, x/y skew) through the JS API and the Node
// CLI: the same options and ranges as the native CLI (cli/commands.json,
// core/src/sim/simulator.cpp); byte parity with the native CLI is in
// parity.test.mjs.
import test from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { m } from './helpers/setup.js';

const bin = fileURLToPath(new URL('../bin/magcal.js', import.meta.url));
const cli = (args) => spawnSync(process.execPath, [bin, ...args], { encoding: 'utf8', maxBuffer: 1 << 26 });

test('the new options are off by default: the same capture as without them', () => {
  const a = m.simulate({ seed: 9 });
  const b = m.simulate({ seed: 9, noiseCorrelation: 0, wobbleDeg: 0, pausesPerTurn: 0, distortionDeg: 0, temperatureDriftPct: 0, xySkew: 0 });
  assert.deepEqual(Array.from(a.sets[3].x), Array.from(b.sets[3].x));
  assert.deepEqual(Array.from(a.sets[3].y), Array.from(b.sets[3].y));
});

test('pauses hold the true roll still', () => {
  const s = m.simulate({ seed: 3, pausesPerTurn: 2, pauseFraction: 0.2, noise: 0, quantisation: 0 });
  const r = s.sets[0].trueRollDeg;
  let still = 0;
  for (let i = 1; i < r.length; i++) if (r[i] === r[i - 1]) still++;
  assert.equal(still, 72); // two pauses of 0.2 * 360 / 2 = 36 sample periods
});

test('out-of-range values are refused by name', () => {
  for (const [o, name] of [[{ noiseCorrelation: 1 }, 'noise_correlation'], [{ wobbleDeg: -1 }, 'wobble_deg'],
    [{ pausesPerTurn: 101 }, 'pauses_per_turn'], [{ pauseFraction: 0 }, 'pause_fraction'], [{ distortionDeg: 11 }, 'distortion_deg'],
    [{ temperatureDriftPct: 30 }, 'temperature_drift_pct'], [{ xySkew: 2 }, 'xy_skew']])
    assert.throws(() => m.simulate(o), new RegExp(name), JSON.stringify(o));
  assert.throws(() => m.simulate({ pausesPerTurn: 1.5 }), /pausesPerTurn must be an integer/);
  const r = cli(['simulate', '--xy-skew', '1.5']);
  assert.equal(r.status, 2);
  assert.match(r.stderr, /xy_skew: must be in \[0, 1\]/);
  assert.match(cli(['simulate', '--pauses', '-1']).stderr, /pauses/);
});

test('--truth-out writes the true roll of every sample, line for line', () => {
  const dir = mkdtempSync(join(tmpdir(), 'magcal-sim-'));
  const truth = join(dir, 'truth.csv');
  const r = cli(['simulate', '--seed', '4', '--distortion', '2', '--samples', '40', '--turns', '2', '--truth-out', truth]);
  assert.equal(r.status, 0, r.stderr);
  const lines = readFileSync(truth, 'utf8').trim().split('\n');
  const capture = r.stdout.trim().split('\n');
  assert.equal(lines[0], 'azimuth_deg,turn,t_s,true_roll_deg');
  assert.equal(lines.length, capture.length);
  assert.equal(lines.length, 1 + 8 * 2 * 40);
  const s = m.simulate({ seed: 4, distortionDeg: 2, samplesPerTurn: 40, turnsPerAzimuth: 2 });
  assert.equal(Number(lines[41].split(',')[3]), s.sets[0].trueRollDeg[40]);
  assert.equal(lines[41].split(',')[1], '1');
});
