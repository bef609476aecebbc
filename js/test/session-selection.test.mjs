// The turn selection is written twice: in the JS capture session
// (azimuth-set.js selectedRange, which the page applies live) and in the
// core (magcal/turn_selection.hpp, which magcal calibrate applies to a
// session file). A session restored here and the same file read by the CLI
// must select the same samples: the same count per azimuth, the same
// calibration, and the same refusal when a turn is missing.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { createMagcal } from '../src/index.node.js';
import { CaptureSession } from '../src/capture/index.js';

const bin = fileURLToPath(new URL('../bin/magcal.js', import.meta.url));
const fixture = fileURLToPath(new URL('../../tests/data/session-page.json', import.meta.url));
const dir = mkdtempSync(join(tmpdir(), 'magcal-selection-'));
const m = await createMagcal({ simulator: 'atStart' });

/** A session of `sim`'s sets fed as a capture feeds them, with `selections` per azimuth. */
function captured(sim, selections) {
  const azimuthsDeg = sim.sets.map((/** @type {any} */ s) => s.azimuthDeg);
  const s = new CaptureSession(m, { azimuthsDeg, maxSamplesPerAzimuth: 500_000 });
  for (const set of sim.sets) {
    s.setAzimuth(set.azimuthDeg);
    for (let i = 0; i < set.x.length; i += 1000)
      s.addSamples({ x: set.x.subarray(i, i + 1000), y: set.y.subarray(i, i + 1000), t: set.t.subarray(i, i + 1000) });
  }
  s.flushCoverage();
  for (const [a, sel] of Object.entries(selections)) s.selectTurns(Number(a), sel);
  return s;
}

/** The CLI on the file against this package on the same text, restored as the page restores it; `calibrates`: which of the two outcomes is expected. */
function agree(/** @type {string} */ name, /** @type {string} */ text, calibrates = true) {
  const path = join(dir, `${name}.json`);
  writeFileSync(path, text);
  const r = spawnSync(process.execPath, [bin, 'calibrate', path, '--json'], { maxBuffer: 64 << 20 });
  const s = CaptureSession.fromJSON(m, text);
  try {
    let sets;
    try {
      sets = s.selectedSets();
    } catch (e) {
      const err = /** @type {any} */ (e);
      assert.ok(!calibrates, `${name}: the package refuses: ${err.message}`);
      assert.equal(r.status, 1, `${name}: the CLI calibrated what the package refuses (${err.message})`);
      assert.equal(r.stderr.toString(), `magcal calibrate: ${path}: ${err.message} (${err.code})\n`, name);
      return;
    }
    assert.ok(calibrates, `${name}: the package calibrates what should be refused`);
    assert.equal(r.status, 0, `${name}: ${r.stderr}`);
    const doc = JSON.parse(r.stdout.toString());
    const cal = m.calibrate(sets);
    assert.deepEqual(doc.report.azimuths.map((/** @type {any} */ a) => a.samples), sets.map((x) => x.x.length), `${name}: samples per azimuth`);
    assert.deepEqual(doc.report.azimuths.map((/** @type {any} */ a) => a.azimuth_deg), sets.map((x) => x.azimuthDeg), `${name}: azimuths`);
    const K = cal.K.flat ? cal.K.flat() : Array.from(cal.K);
    const cliK = doc.K.flat ? doc.K.flat() : Array.from(doc.K);
    K.forEach((k, i) => assert.ok(Math.abs(k - cliK[i]) <= 1e-12 * Math.max(1, Math.abs(k)), `${name}: K[${i}] ${k} vs ${cliK[i]}`));
  } finally {
    s.close();
  }
}

test('the page\'s exported session: the same samples and calibration', () => {
  agree('page', readFileSync(fixture, 'utf8'));
});

test('every selection of a two-turn capture, and a turn not there', () => {
  const sim = m.simulate({ seed: 4, azimuthsDeg: [0, 120, 240], turnsPerAzimuth: 2, samplesPerTurn: 200 });
  for (const [name, sel] of /** @type {[string, Record<number, 'all' | number>][]} */ ([
    ['all', {}], ['first', { 0: 0, 120: 0, 240: 0 }], ['second', { 0: 1, 120: 1, 240: 'all' }], ['third', { 120: 2 }]])) {
    const s = captured(sim, sel);
    agree(name, JSON.stringify(s), name !== 'third');
    s.close();
  }
});

test('a set of more than one chunk of moments (100,000 samples) selects the same turn', { timeout: 300_000 }, () => {
  const sim = m.simulate({ seed: 8, azimuthsDeg: [0, 90, 180], turnsPerAzimuth: 3, samplesPerTurn: 45_000 });
  const s = captured(sim, { 0: 2, 90: 1, 180: 0 });
  agree('large', JSON.stringify(s));
  s.close();
});

test('too few samples and an unfitted set: the same refusal', () => {
  const sim = m.simulate({ seed: 2, azimuthsDeg: [0, 90], samplesPerTurn: 60 });
  const s = captured(sim, {});
  s.addAzimuth(180);
  s.setAzimuth(180);
  s.addSamples({ x: [1, 2, 3], y: [1, 2, 4] });
  agree('few', JSON.stringify(s), false);
  s.close();
});
