// magcal in a webpack 5 app, with defaults only: the wasm found by the
// glue's own new URL(..., import.meta.url), the worker and the simulator's
// module as chunks webpack splits off.
import { createMagcal, calibrationToJSON } from 'magcal';
import { calibrateInWorker } from 'magcal/worker';

const out = document.getElementById('out');
(async () => {
  try {
    const m = await createMagcal();
    const simulatorBefore = m.simulatorLoaded;
    await m.loadSimulator();
    const { sets, truth } = m.simulate({ seed: 11 });
    const cal = m.calibrate(sets);
    const viaWorker = await calibrateInWorker(sets);
    const wasmUrl = performance.getEntriesByType('resource').map((r) => new URL(r.name).pathname).find((p) => p.endsWith('.wasm'));
    const result = { b: cal.b, K: cal.K, truthB: truth.b, json: calibrationToJSON(cal), wasmUrl, simulatorBefore,
      worker: calibrationToJSON(viaWorker) === calibrationToJSON(cal) };
    out.textContent = JSON.stringify(result, null, 2);
    window.result = result;
  } catch (e) {
    out.textContent = String(e && e.stack || e);
    window.result = { error: String(e && e.stack || e) };
  }
})();
