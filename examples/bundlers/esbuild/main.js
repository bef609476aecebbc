// magcal bundled by esbuild: the wasm URL from the file loader, the worker
// script from its own entry point.
import { createMagcal, calibrationToJSON } from 'magcal';
import { calibrateInWorker } from 'magcal/worker';
import wasmUrl from 'magcal/wasm';

const out = document.getElementById('out');
try {
  const m = await createMagcal({ wasmUrl });
  await m.loadSimulator();  // the simulator's module, on demand (a dynamic import the bundler split off)
  const { sets, truth } = m.simulate({ seed: 11 });
  const cal = m.calibrate(sets);
  const viaWorker = await calibrateInWorker(sets, undefined, { wasmUrl, workerUrl: '/magcal-worker.js' });
  const result = { b: cal.b, K: cal.K, truthB: truth.b, json: calibrationToJSON(cal), wasmUrl,
    worker: calibrationToJSON(viaWorker) === calibrationToJSON(cal) };
  out.textContent = JSON.stringify(result, null, 2);
  window.result = result;
} catch (e) {
  out.textContent = String(e && e.stack || e);
  window.result = { error: String(e && e.stack || e) };
}
