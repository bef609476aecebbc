// Compile-only use of every declaration (tsc --noEmit --strict); never run.
import {
  createMagcal, calibrationToJSON, calibrationFromJSON, MagcalError, STATUS_NAMES, SCHEMA, SCHEMA_VERSION, MAX_SAMPLES_PER_CALL,
  type Calibration, type CalibrationResult, type EllipseFit, type StatusCode, type ErrorCode,
  batchSummaryCsv, summaryRecord, summaryFields, numberText, SUMMARY_COLUMNS, LIBRARY_VERSION, type BatchUnitResult, type SummaryRecord,
} from 'magcal';
import { calibrateInWorker, createCalibrationWorker, type CalibrationWorker } from 'magcal/worker';

async function use(): Promise<void> {
  const m = await createMagcal();
  const sim = m.simulate({ seed: 3n, azimuthsDeg: [0, 90, 180, 270], noise: 2 });
  const cal: CalibrationResult = m.calibrate(sim.sets, { method: 'mse', fit: 'lsq', preset: 'document' });
  const cal2 = m.calibrate({ xy: new Float64Array(20), counts: [10], azimuthsDeg: [0] });
  const many: BatchUnitResult[] = m.calibrateMany([{ unit: 'SN-1', sets: sim.sets, options: { method: 'mse' } }], { minGrade: 'C' });
  const rec: SummaryRecord = summaryRecord(many[0], { file: 'a.csv', inputSha256: '00', createdUtc: '2026-12-24T12:00:00Z' });
  const csv: string = batchSummaryCsv([rec]) + summaryFields(rec).join() + numberText(rec.k11 ?? NaN) + SUMMARY_COLUMNS[0] + LIBRARY_VERSION;
  const failed: boolean = many[0].status === 'failed' && many[0].calibration === null && csv.length > 0;
  const k11: number = cal.K[0][0] + cal2.b[1];
  const grade: string = cal.report.quality.grade + cal.report.azimuths[0].rawCentre[0];
  const text: string = calibrationToJSON(cal);
  const back: Calibration = calibrationFromJSON(text);
  const r = m.apply(back, sim.sets[0].x, [1, 2, 3], { headingDeg: 45 });
  const roll: Float64Array = r.rollDeg;
  const fit: EllipseFit = m.fitEllipse({ x: sim.sets[0].x, y: sim.sets[0].y }, { method: 'taubin' });
  const turns: number[] = m.turnStarts(new Float64Array(8), fit);
  const cov: number = m.coverage({ xy: [1, 2, 3, 4] }, fit).coveredDeg;
  const p = m.createStreamParser({ x: 'mx', y: 2, delimiter: ',', maxLineLength: 1024 });
  const b = p.feed(new Uint8Array([49, 44, 50, 10]));
  const sets = m.groupByAzimuth([b, p.finish()], p.labels);
  const n: number = p.rejectedCount + p.rejected.length + sets[0].x.length;
  const live = m.createLiveFit();
  live.addPoint(1, 2);
  const lf: EllipseFit = live.fit({ method: 'direct' });
  live.close();
  const tr = m.createTracker(back, { smoothLagDeg: 180, smoothMaxSamples: 8192 });
  const now: Float64Array = tr.push(sim.sets[0].x, sim.sets[0].y);
  const later: Float64Array = tr.smoothed();
  const rest: Float64Array = tr.finish();
  void (now.length + later.length + rest.length);
  tr.close();
  const w: CalibrationWorker = createCalibrationWorker({ wasmUrl: new URL('https://example.org/magcal_wasm.wasm') });
  const viaWorker: CalibrationResult = await w.calibrate(sim.sets);
  w.terminate();
  await calibrateInWorker(sim.sets, { rejectOutliers: false }, { workerUrl: '/w.js', wasmBinary: new ArrayBuffer(8) });
  // Where the wasm comes from: one of three options.
  await createMagcal({ wasmUrl: '/assets/magcal_wasm.wasm' });
  await createMagcal({ locateFile: (path, prefix) => prefix + path });
  await createMagcal({ wasmBinary: new Uint8Array(8) });
  // @ts-expect-error an unknown loader option is a type error
  await createMagcal({ wasmPath: 'x' });
  const heap: number = m.heapBytes;
  // Disposal: `using` and [Symbol.dispose] on everything that owns wasm memory.
  {
    using t2 = m.createTracker(back);
    using p2 = m.createStreamParser();
    using l2 = m.createLiveFit();
    void [t2.push(1, 2), p2.feed('1,2\n'), l2.count, heap];
  }
  m.createTracker(back)[Symbol.dispose]();
  try {
    m.calibrate([]);
  } catch (e) {
    if (e instanceof MagcalError) {
      const code: ErrorCode = e.code;
      // @ts-expect-error LOAD_FAILED is the package's code, not a status of the core
      const status: StatusCode = e.code;
      if (code === 'LOAD_FAILED') void [e.details?.url, e.details?.option];
      void [code, status];
    }
  }
  // @ts-expect-error an unknown method name is a type error
  m.calibrate(sim.sets, { method: 'best' });
  // @ts-expect-error sets need an azimuth
  m.calibrate([{ x: [1], y: [2] }]);
  // @ts-expect-error apply needs both axes
  m.apply(back, [1]);
  const names: readonly string[] = STATUS_NAMES;
  void [k11, grade, roll, turns, cov, n, lf, viaWorker, names, SCHEMA, SCHEMA_VERSION, MAX_SAMPLES_PER_CALL, m.defaultOptions('document').computeUncertainty];
}
void use;

import { wrapDeg, type Verification } from '../index.js';
function checkVerify(m: import('../index.js').Magcal, cal: import('../index.js').Calibration): void {
  const v: Verification = m.verify(cal, { x: [1, 2], y: [3, 4], azimuthDeg: [0, 0], t: [0, 1] }, [10, 20], { bins: 36, zero: 'azimuth', referenceScale: -1 });
  console.log(v.overall.rmsDeg, v.coefficients?.B, v.card[0].fromDeg, v.azimuths[0].azimuthDeg, v.lag.determined ? v.lag.lag : v.lag.reason, v.lag.removed?.rmsDeg, wrapDeg(190));
}
void checkVerify;
