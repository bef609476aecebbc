// Compile-only check of capture.d.ts: `npx tsc --noEmit --strict capture.d.ts test/capture/types.check.ts`.
import { createMagcal } from '../../index.js';
import {
  CaptureSession, openSerialCapture, createSessionStore, autoSave, calibrationHeader, captureFromStream, replayCsv,
  type AzimuthCoverage, type SaveResult,
} from '../../capture.js';

async function main(): Promise<void> {
  const m = await createMagcal();
  const s = new CaptureSession(m, { azimuthsDeg: [0, 90, 180, 270], turnSelection: 'one' });
  s.addEventListener('coverage', (e) => {
    const c: AzimuthCoverage = e.detail;
    console.log(c.coveredDeg.toFixed(1), c.turns);
  });
  s.addSamples({ x: [1, 2], y: [3, 4] });
  s.nextAzimuth();
  const cov: AzimuthCoverage[] = s.coverage();
  console.log(cov.length, s.missingAzimuths().join(','));
  const cal = s.calibrate({ preset: 'document' });
  console.log(calibrationHeader(cal));
  const store = createSessionStore({ maxChars: 1000 });
  const r: SaveResult = store.save(s);
  if (!r.ok) console.log(r.reason, r.message);
  autoSave(s, store, { onResult: (x) => console.log(x.ok) }).stop();
  const port = { open: async () => {}, close: async () => {}, readable: null };
  const cap = await openSerialCapture(port, { session: s, baudRate: 9600 });
  cap.addEventListener('close', (e) => console.log(e.detail.reason));
  const restored = CaptureSession.fromJSON(m, JSON.stringify(s));
  console.log(restored.checksum());
  async function* lines() { yield 'x,y\n1,2\n'; }
  await captureFromStream(lines(), s).done;
  await replayCsv('t,x,y\n0,1,2\n', s, { rateHz: 1000 });
}
void main;

import { openSerialPortCapture, captureSerialPort, type SerialPortLinkResult } from '../../capture.js';
async function serial(): Promise<void> {
  const m = await createMagcal();
  const session = new CaptureSession(m);
  const c = await openSerialPortCapture('/dev/ttyUSB0', { session, baudRate: 115200, serialOptions: { parity: 'even', dataBits: 7 } });
  console.log(c.path, (await c.close()).reason);
  const link = await captureSerialPort('/dev/ttyACM0', { session, retryMs: 100 });
  link.addEventListener('disconnect', (e) => console.log(e.detail.result.samples, e.detail.connection));
  const r: SerialPortLinkResult = await link.stop();
  console.log(r.connections);
}
void serial;
