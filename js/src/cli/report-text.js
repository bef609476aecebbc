/**
 * The text report of `magcal calibrate` (cli/report_text.cpp), digit for digit.
 * @module magcal/cli/report-text
 */
import { fmtF, pad } from './format.js';

/**
 * @param {string} source @param {{lines: number, samples: number, rejected: number}} input
 * @param {import('../../index.d.ts').CalibrationResult} c
 * @returns {string}
 */
export function printReport(source, input, c) {
  const o = c.options, r = c.report, f = fmtF;
  const out = [];
  out.push(`magcal calibration of ${source === '-' ? '<stdin>' : source}`);
  const n = r.input || { lines: input.lines, samples: input.samples, skipped: 0, header: 0, rejected: input.rejected };
  out.push(`input: ${n.lines} lines: ${n.samples} samples in ${r.azimuths.length} azimuth sets, ${n.skipped} blank or comment, ${n.header} header, ${n.rejected} rejected`);
  out.push(`method ${o.method}, fit ${o.fit}, k_form ${o.kForm}, radius ${o.radius}, bias ${o.bias}`, '');
  out.push(`K = [ ${f(c.K[0][0], 8, 12)} ${f(c.K[0][1], 8, 12)} ]    h = K (h_m - b)`);
  out.push(`    [ ${f(c.K[1][0], 8, 12)} ${f(c.K[1][1], 8, 12)} ]`);
  out.push(Number.isFinite(r.bStderr[0])
    ? `b = [ ${f(c.b[0], 4, 12)} ${f(c.b[1], 4, 12)} ]    stderr [ ${f(r.bStderr[0], 4)} ${f(r.bStderr[1], 4)} ]`
    : `b = [ ${f(c.b[0], 4, 12)} ${f(c.b[1], 4, 12)} ]    stderr unknown`);
  out.push(`calibrated radius ${f(r.outputRadius, 4)}; optimal centre c* [ ${f(r.optimalCentre[0], 4)} ${f(r.optimalCentre[1], 4)} ]`, '');
  const heads = ['azimuth', 'samples', 'used', 'outl', 'sat', 'centre_x', 'centre_y', 'radius', 'rms_geo', 'cover', 'turns', 'roll_rms'];
  const widths = [8, 8, 8, 5, 5, 11, 11, 10, 9, 8, 6, 9];
  out.push(heads.map((h, i) => pad(h, widths[i])).join(' '));
  for (const a of r.azimuths)
    out.push([
      f(a.azimuthDeg, 2, 8), pad(a.samples, 8), pad(a.used, 8), pad(a.outliers.length, 5), pad(a.saturated.length, 5),
      f(a.rawCentre[0], 3, 11), f(a.rawCentre[1], 3, 11), f(a.radius, 3, 10), f(a.rmsGeometric, 4, 9),
      f(a.coverageDeg, 1, 8), pad(a.turns, 6), f(a.predictedRollRmsDeg, 4, 9),
    ].join(' '));
  out.push('', `centre spread of calibrated circles: raw ${f(r.centreSpreadRaw, 4)}, translated ${f(r.centreSpreadTranslated, 4)}`);
  out.push(Number.isFinite(r.predictedRollRmsDeg)
    ? `predicted roll error: ${f(r.predictedRollRmsDeg, 4)} deg RMS`
    : 'predicted roll error: unknown (one azimuth, or sets too small to measure their noise)');
  if (c.azimuthOffset)
    out.push(`azimuth offset: m [ ${f(c.azimuthOffset.m[0], 4)} ${f(c.azimuthOffset.m[1], 4)} ], n [ ${f(c.azimuthOffset.n[0], 4)} ${f(c.azimuthOffset.n[1], 4)} ]`);
  if (o.method === 'joint') out.push(`joint iterations: ${r.jointIterations}`);
  out.push(`quality: ${r.quality.grade}`);
  for (const reason of r.quality.reasons) out.push(`  - ${reason}`);
  return out.join('\n') + '\n';
}
