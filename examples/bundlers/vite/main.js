// magcal in a Vite app: the wasm's URL from Vite's ?url import, the
// calibration worker bundled by Vite from magcal/worker.
import { createMagcal, calibrationToJSON } from 'magcal';
import { calibrateInWorker } from 'magcal/worker';
import wasmUrl from 'magcal/wasm?url';

const out = document.getElementById('out');
try {
  const m = await createMagcal({ wasmUrl });
  await m.loadSimulator();  // the simulator's module, on demand (a dynamic import the bundler split off)
  const { sets, truth } = m.simulate({ seed: 11 });
  const cal = m.calibrate(sets);
  const viaWorker = await calibrateInWorker(sets, undefined, { wasmUrl });
  // The default lookup (new URL('magcal_wasm.wasm', import.meta.url)) works in a Vite build too.
  const viaDefault = (await createMagcal()).calibrate(sets);
  const result = { b: cal.b, K: cal.K, truthB: truth.b, json: calibrationToJSON(cal), wasmUrl,
    worker: calibrationToJSON(viaWorker) === calibrationToJSON(cal), fallback: calibrationToJSON(viaDefault) === calibrationToJSON(cal) };
  out.textContent = JSON.stringify(result, null, 2);
  window.result = result;
} catch (e) {
  out.textContent = String(e && e.stack || e);
  window.result = { error: String(e && e.stack || e) };
}
