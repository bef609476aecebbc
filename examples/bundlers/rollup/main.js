// magcal bundled by Rollup: the wasm found by the glue's own
// new URL(..., import.meta.url) (emitted by the import-meta-assets plugin),
// the simulator's module as a chunk, the worker script as its own input.
import { createMagcal, calibrationToJSON } from 'magcal';
import { calibrateInWorker } from 'magcal/worker';

const out = document.getElementById('out');
try {
  const m = await createMagcal();
  const simulatorBefore = m.simulatorLoaded;
  await m.loadSimulator();
  const { sets, truth } = m.simulate({ seed: 11 });
  const cal = m.calibrate(sets);
  const viaWorker = await calibrateInWorker(sets, undefined, { workerUrl: '/magcal-worker.js' });
  const wasmUrl = performance.getEntriesByType('resource').map((r) => new URL(r.name).pathname).find((p) => p.endsWith('.wasm'));
  const result = { b: cal.b, K: cal.K, truthB: truth.b, json: calibrationToJSON(cal), wasmUrl, simulatorBefore,
    worker: calibrationToJSON(viaWorker) === calibrationToJSON(cal) };
  out.textContent = JSON.stringify(result, null, 2);
  window.result = result;
} catch (e) {
  out.textContent = String(e && e.stack || e);
  window.result = { error: String(e && e.stack || e) };
}
