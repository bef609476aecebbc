// The roll correction (schema version 2) through the JS package: read and
// written byte for byte as the native CLI writes it, applied by the wasm as
// by the native `magcal apply`.
import test from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { calibrationFromJSON, calibrationToJSON } from '../src/index.node.js';
import { m } from './helpers/setup.js';

const data = (f) => fileURLToPath(new URL(`../../tests/data/${f}`, import.meta.url));
const text = readFileSync(data('verify-cal-corrected.json'), 'utf8');
const native = process.env.MAGCAL_NATIVE_CLI;

test('a version-2 calibration reads and writes back byte for byte', () => {
  const cal = calibrationFromJSON(text);
  assert.equal(cal.correction.order >= 2, true);
  assert.equal(cal.correction.sinDeg.length, cal.correction.order);
  assert.equal(calibrationToJSON(cal), text);
  const plain = { ...cal, correction: null };
  assert.match(calibrationToJSON(plain), /"version": 1,/);
});

test('apply() applies the correction; the rolls equal the native CLI\'s', (t) => {
  const cal = calibrationFromJSON(text);
  const rows = readFileSync(data('verify-rig-distorted.csv'), 'utf8').trim().split('\n').slice(1, 201).map((l) => l.split(',').map(Number));
  const x = rows.map((r) => r[1]), y = rows.map((r) => r[2]);
  const corrected = m.apply(cal, x, y).rollDeg;
  const plain = m.apply({ ...cal, correction: null }, x, y).rollDeg;
  let moved = 0;
  for (let i = 0; i < x.length; i++) moved = Math.max(moved, Math.abs(corrected[i] - plain[i]));
  // verify-cal-corrected.json: order 2 fitted on verify-rig-distorted.csv, its sin r term the simulator's 1 deg.
  assert.ok(moved > 0.1 && moved < 1.5, `the correction moves the roll by ${moved} deg`);
  // A correction that would fold the roll back is the core's to refuse.
  assert.throws(() => m.apply({ ...cal, correction: { order: 1, constantDeg: 0, sinDeg: [40], cosDeg: [0] } }, x, y), /would not turn once per turn/);
  if (!native) return t.skip('MAGCAL_NATIVE_CLI not set: the native apply is not compared');
  const csv = 'x,y\n' + rows.map((r) => `${r[1]},${r[2]}`).join('\n') + '\n';
  const r = spawnSync(native, ['apply', '--calibration', data('verify-cal-corrected.json'), '-'], { input: csv, encoding: 'utf8' });
  assert.equal(r.status, 0, r.stderr);
  const rolls = r.stdout.trim().split('\n').slice(1).map((l) => Number(l.split(',')[2]));
  assert.equal(rolls.length, x.length);
  for (let i = 0; i < x.length; i++) assert.ok(Math.abs(rolls[i] - corrected[i]) <= 6e-7, /* the CLI prints 6 decimals */ `sample ${i}: ${rolls[i]} vs ${corrected[i]}`);
});
