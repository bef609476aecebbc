// Writes tests/data/session-page.json: the document the page's Export
// session writes (JSON.stringify of its CaptureSession, js/app/session-files.js)
// for four azimuths of two simulated turns each, the page calibrated:
// 0 deg with turnSelection 'one' (its first turn), 90 deg its second turn,
// 180 and 270 deg all samples. tests/cli/test_session.py and
// js/test/cli-parity.test.mjs read it. Run after scripts/build-wasm.sh:
//   node js/scripts/make-session-fixture.mjs tests/data/session-page.json
import { writeFileSync } from 'node:fs';
import { createMagcal } from '../src/index.node.js';
import { CaptureSession } from '../src/capture/index.js';

const m = await createMagcal({ simulator: 'atStart' });
const sim = m.simulate({ seed: 21, azimuthsDeg: [0, 90, 180, 270], turnsPerAzimuth: 2, samplesPerTurn: 90 });
const s = new CaptureSession(m, { azimuthsDeg: [0, 90, 180, 270], turnSelection: 'one' });
for (const set of sim.sets) {
  s.setAzimuth(set.azimuthDeg);
  for (let i = 0; i < set.x.length; i += 7)
    s.addSamples({ x: set.x.subarray(i, i + 7), y: set.y.subarray(i, i + 7), t: set.t.subarray(i, i + 7) });
}
s.flushCoverage();
s.selectTurns(90, 1);
s.selectTurns(180, 'all');
s.selectTurns(270, 'all');
s.calibrate();
s.createdAt = '2026-12-24T12:00:00.000Z';
const doc = { ...s.toJSON(), savedAt: '2026-12-24T12:05:00.000Z' };
writeFileSync(process.argv[2], JSON.stringify(doc));
s.close();
