import test from 'node:test';
import assert from 'node:assert/strict';
import { MagcalError } from '../src/index.node.js';
import { calibrateInWorker, createCalibrationWorker } from '../src/worker.node.js';
import { m, sim } from './helpers/setup.js';

test('calibrateInWorker gives exactly what calibrate gives', async () => {
  const options = { method: 'mse', fit: 'taubin' };
  assert.deepEqual(await calibrateInWorker(sim.sets, options), m.calibrate(sim.sets, options));
});

test('errors from the worker are MagcalErrors with the same code', async () => {
  await assert.rejects(calibrateInWorker([]), (e) => e instanceof MagcalError && e.code === 'TOO_FEW_SAMPLES');
  await assert.rejects(calibrateInWorker('nope'), (e) => e instanceof MagcalError && e.code === 'INVALID_ARGUMENT');
});

test('one worker serves many calls, concurrently, while the main thread stays free', async () => {
  const w = createCalibrationWorker();
  try {
    const big = m.simulate({ seed: 4, samplesPerTurn: 20_000 }).sets;
    let ticks = 0;
    const timer = setInterval(() => ticks++, 1);
    const [a, b] = await Promise.all([w.calibrate(big), w.calibrate(sim.sets, { method: 'traditional' })]);
    clearInterval(timer);
    assert.equal(a.report.azimuths[0].samples, 20_000);
    assert.equal(b.options.method, 'traditional');
    assert.ok(ticks > 0, 'the event loop ran during the calibration');
  } finally {
    w.terminate();
  }
});

test('a worker takes the wasm from wasmBinary or wasmUrl; a bad wasmUrl rejects its calls', async () => {
  const { readFileSync } = await import('node:fs');
  const wasm = new URL('../dist/magcal_wasm.wasm', import.meta.url);
  const ref = m.calibrate(sim.sets);
  assert.deepEqual(await calibrateInWorker(sim.sets, undefined, { wasmBinary: readFileSync(wasm) }), ref);
  assert.deepEqual(await calibrateInWorker(sim.sets, undefined, { wasmUrl: wasm }), ref);
  await assert.rejects(calibrateInWorker(sim.sets, undefined, { wasmUrl: new URL('nope.wasm', wasm) }), (e) => e instanceof MagcalError && /nope\.wasm/.test(e.message));
  assert.throws(() => createCalibrationWorker({ locateFile: () => 'x' }), (e) => e instanceof MagcalError && e.code === 'INVALID_ARGUMENT');
});
