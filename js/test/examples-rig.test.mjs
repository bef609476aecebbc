// examples/node/rig.mjs: the recorded rig session under examples/data/
// replays without hardware to the same calibration and verification as the
// library computes from the file; live, against a socat pty fed by
// examples/node/simulated-rig.mjs, it records those same bytes again.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { m } from './helpers/setup.js';
import { socatMissing, startPtyPair, waitFor } from './helpers/pty.js';

const root = fileURLToPath(new URL('../../', import.meta.url));
const rig = join(root, 'examples/node/rig.mjs');
const recording = join(root, 'examples/data/rig-session.csv');
const dir = mkdtempSync(join(tmpdir(), 'magcal-rig-'));
const RAD = Math.PI / 180;

/** The recording parsed by the library itself: sets for calibrate() and the encoder column. */
function fromFile() {
  const p = m.createStreamParser({ azimuth: 'azimuth_deg', time: 'encoder' });
  const batches = [p.feed(readFileSync(recording)), p.finish()];
  const col = (k) => batches.flatMap((b) => Array.from(b[k].subarray(0, b.count)));
  return { sets: m.groupByAzimuth(batches), x: col('x'), y: col('y'), az: col('azimuthDeg'), enc: col('t'), rejected: p.rejectedCount };
}

test('rig.mjs --replay examples/data/rig-session.csv: calibration and verification as computed from the file', { timeout: 60_000 }, () => {
  const size = readFileSync(recording).length;
  assert.ok(size < 300_000, `the recording is small (${size} B)`);
  const out = join(dir, 'replay.json');
  const r = spawnSync(process.execPath, [rig, '--replay', recording, '--out', out], { encoding: 'utf8' });
  assert.equal(r.status, 0, r.stderr);
  assert.match(r.stderr, /rig: capture ended \(end\): 2880 samples in 8 azimuths/);
  const res = JSON.parse(readFileSync(out, 'utf8'));
  const f = fromFile();
  assert.equal(f.rejected, 0);
  assert.equal(res.samples, 2880);
  assert.deepEqual(res.coverage.map((c) => [c.azimuthDeg, c.samples, c.turns]), [0, 45, 90, 135, 180, 225, 270, 315].map((a) => [a, 360, 1]));
  const want = m.calibrate(f.sets);
  assert.deepEqual(res.calibration.K, want.K);
  assert.deepEqual(res.calibration.b, want.b);
  const v = m.verify(want, { x: f.x, y: f.y, azimuthDeg: f.az }, f.enc);
  assert.equal(res.verification.overall.rmsDeg, v.overall.rmsDeg);
  assert.deepEqual(res.verification.coefficients, v.coefficients);
  // Against the simulator's truth (the rig is seed 61, encoder = true roll + 12.5 deg at 0.01 deg):
  const sim = m.simulate({ seed: 61 });
  const errs = sim.sets.flatMap((s) => {
    const roll = m.apply(want, s.x, s.y, { headingDeg: s.azimuthDeg }).rollDeg;
    return Array.from(roll, (q, i) => Math.atan2(Math.sin((q - s.trueRollDeg[i]) * RAD), Math.cos((q - s.trueRollDeg[i]) * RAD)) / RAD);
  });
  const mean = Math.atan2(errs.reduce((a, e) => a + Math.sin(e * RAD), 0), errs.reduce((a, e) => a + Math.cos(e * RAD), 0)) / RAD;
  const rms = Math.sqrt(errs.reduce((a, e) => a + (e - mean) ** 2, 0) / errs.length);
  assert.ok(Math.abs(res.verification.overall.rmsDeg - rms) <= 0.05 * rms, `RMS ${res.verification.overall.rmsDeg} vs simulated ${rms}`);
  assert.ok(Math.abs(res.verification.overall.meanDeg - (mean - 12.5)) < 0.01, `offset ${res.verification.overall.meanDeg} vs ${mean - 12.5}`);
});

test('rig.mjs --port over a socat pty with simulated-rig.mjs: the same bytes as the recording, the same result as its replay',
  { skip: socatMissing(), timeout: 120_000 }, async () => {
    const pty = await startPtyPair(join(dir, 'dev'), join(dir, 'port'));
    const live = join(dir, 'live.json'), rec = join(dir, 'rec.csv'), again = join(dir, 'again.json');
    let child;
    try {
      child = spawn(process.execPath, [rig, '--port', pty.port, '--record', rec, '--out', live, '--idle', '1.5'], { stdio: ['ignore', 'ignore', 'pipe'] });
      let err = '';
      child.stderr.on('data', (d) => (err += d));
      const exit = new Promise((res) => child.on('close', res));
      await waitFor(() => err.includes('open at 115200 baud'), 'rig.mjs to open the port');
      const w = spawnSync(process.execPath, [join(root, 'examples/node/simulated-rig.mjs'), pty.device], { encoding: 'utf8' });
      assert.equal(w.status, 0, w.stderr);
      assert.equal(await exit, 0, err);
    } finally {
      if (child && child.exitCode === null) child.kill('SIGKILL');
      await pty.stop();
    }
    assert.ok(readFileSync(rec).equals(readFileSync(recording)), 'the live recording is examples/data/rig-session.csv byte for byte');
    const r = spawnSync(process.execPath, [rig, '--replay', rec, '--out', again], { encoding: 'utf8' });
    assert.equal(r.status, 0, r.stderr);
    const a = JSON.parse(readFileSync(live, 'utf8')), b = JSON.parse(readFileSync(again, 'utf8'));
    assert.deepEqual(a.calibration, b.calibration);
    assert.deepEqual(a.verification, b.verification);
    assert.equal(a.source.port, pty.port);
  });
