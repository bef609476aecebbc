// The calibration report and the exports (JSON document, C header).
import { calibrationToJSON } from '../src/index.web.js';
import { device, loadDevice } from './device-lazy.js';

/** @typedef {import('../index.d.ts').Calibration} Calibration */

/** @param {number} v @param {number} [d] */
const fmt = (v, d = 4) => (Number.isFinite(v) ? v.toFixed(d) : '—');
/** Four significant digits at least: 0.2134 G is not "0.2". @param {number} v */
const fmtU = (v) => (Number.isFinite(v) ? (Math.abs(v) >= 1000 ? v.toFixed(1) : Number(v.toPrecision(4)).toString()) : '—');
/** @param {unknown} s */
const esc = (s) => String(s).replace(/[&<>"]/g, (c) => (/** @type {Record<string, string>} */ ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }))[c]);

/** The grade's bands (the core's limits().gradeBandDeg) as one line. @param {number[]} [bands] */
export const bandsText = (bands = []) => (bands.length ? `A ≤ ${bands[0]}°, B ≤ ${bands[1]}°, C ≤ ${bands[2]}°, D ≤ ${bands[3]}°, E above (predicted roll error on new turns)` : '');

/**
 * Pass (true), fail (false) or no verdict (null): the predicted roll error against the user's limit, both in degrees.
 * @param {{ predictedRollRmsDeg?: number } | null | undefined} r @param {number | undefined} limitDeg
 * @returns {boolean | null}
 */
export function passes(r, limitDeg) {
  const err = r?.predictedRollRmsDeg;
  return typeof limitDeg === 'number' && typeof err === 'number' && Number.isFinite(limitDeg) && Number.isFinite(err) ? err <= limitDeg : null;
}

/**
 * The grade's bands and the pass/fail line against the user's limit on the predicted roll error.
 * @typedef {{ passDeg?: number, bands?: number[] }} ReportOptions
 * @param {import('../index.d.ts').CalibrationReport} r @param {ReportOptions} opts
 */
function verdict(r, opts) {
  const limit = opts.passDeg;
  const err = r.predictedRollRmsDeg;
  const pass = passes(r, limit);
  return `<p class="bands muted" id="grade-bands">${esc(bandsText(opts.bands))}</p>` +
    (pass === null ? '' : `<p id="pass-fail" class="verdict ${pass ? 'pass' : 'fail'}" data-pass="${pass}">${pass ? 'PASS' : 'FAIL'}: predicted roll error ${fmt(err, 3)}° ${pass ? '≤' : '>'} the limit of ${limit}°</p>`);
}

/**
 * Renders the report of a calibration into `el` (full-precision K and b in data attributes).
 * @param {HTMLElement} el @param {Calibration | null | undefined} cal @param {boolean} current @param {string} [unit] @param {ReportOptions} [opts]
 */
export function renderReport(el, cal, current, unit = 'counts', opts = {}) {
  const u = esc(unit);
  if (!cal) {
    el.innerHTML = '<p class="muted">No calibration yet. Capture a full turn at every azimuth, then press <kbd>C</kbd>.</p>';
    return;
  }
  const r = cal.report;
  // A calibration with a report has its options too (calibrate() and the JSON reader give both).
  const options = /** @type {import('../index.d.ts').CalibrationOptions} */ (cal.options);
  // Units in the column headers, bare numbers in the cells: one unit per quantity (degrees, the samples' unit).
  const rows = (r?.azimuths ?? []).map((a) => `<tr><td>${Number.isNaN(a.azimuthDeg) ? esc(a.label ?? '?') : a.azimuthDeg}</td><td>${a.samples}</td><td>${a.used}</td>
    <td>${fmtU(a.rawCentre[0])}, ${fmtU(a.rawCentre[1])}</td><td>${fmtU(a.translation[0])}, ${fmtU(a.translation[1])}</td>
    <td>${fmtU(a.semiAxes[0])} / ${fmtU(a.semiAxes[1])}</td><td>${fmtU(a.rmsGeometric)}</td>
    <td>${fmt(a.coverageDeg, 1)}</td><td>${a.turns}</td><td>${fmt(a.predictedRollRmsDeg, 3)}</td></tr>`).join('');
  el.innerHTML = `
    ${current ? '' : '<p class="warn" role="status">The samples changed since this calibration: calibrate again.</p>'}
    <div class="kb" id="cal-values" data-k="${esc(JSON.stringify(cal.K))}" data-b="${esc(JSON.stringify(cal.b))}">
      <div><h3>K</h3><table class="matrix"><tr><td>${fmt(cal.K[0][0], 6)}</td><td>${fmt(cal.K[0][1], 6)}</td></tr>
        <tr><td>${fmt(cal.K[1][0], 6)}</td><td>${fmt(cal.K[1][1], 6)}</td></tr></table></div>
      <div><h3>b (${u})</h3><table class="matrix"><tr><td>${fmtU(cal.b[0])}</td></tr><tr><td>${fmtU(cal.b[1])}</td></tr></table></div>
      ${r ? `<div><h3>Quality</h3><p class="grade grade-${esc(r.quality.grade)}" id="quality-grade">${esc(r.quality.grade)}</p>
        ${verdict(r, opts)}
        <ul>${r.quality.reasons.map((x) => `<li>${esc(x)}</li>`).join('') || '<li>no concerns</li>'}</ul></div>` : ''}
    </div>
    ${r ? `<dl class="metrics">
      <dt>Method</dt><dd>${esc(options.method)} / ${esc(options.fit)} fit</dd>
      <dt>Optimal centre c*</dt><dd>${fmtU(r.optimalCentre[0])}, ${fmtU(r.optimalCentre[1])} ${u}</dd>
      <dt>Centre spread, raw</dt><dd>${fmtU(r.centreSpreadRaw)} ${u}</dd>
      <dt>Centre spread, translated</dt><dd>${fmtU(r.centreSpreadTranslated)} ${u}</dd>
      <dt>Output radius</dt><dd>${fmt(r.outputRadius, 2)} ${u}</dd>
      <dt>Predicted roll error (RMS)</dt><dd>${fmt(r.predictedRollRmsDeg, 3)}°</dd>
    </dl>
    <div class="table-scroll" tabindex="0" role="region" aria-label="Per-azimuth report"><table class="azimuth-report"><thead><tr><th scope="col">Azimuth (°)</th><th scope="col">Samples</th><th scope="col">Used</th><th scope="col">Raw centre (${u})</th><th scope="col">d_i (${u})</th>
      <th scope="col">Semi-axes (${u})</th><th scope="col">RMS residual (${u})</th><th scope="col">Coverage (°)</th><th scope="col">Turns</th><th scope="col">Roll RMS (°)</th></tr></thead><tbody>${rows}</tbody></table></div>
    <details id="report-text-details"><summary>The full report, as <code>magcal calibrate</code> prints it (b uncertainty, offset model, drift)</summary>
      <pre id="report-text" tabindex="0" role="region" aria-label="The text report">${esc(r.text ?? '')}</pre></details>` : ''}`;
}

/**
 * The two export texts of a calibration (the header with include guard,
 * azimuth offset and provenance), and its id. The header and the id come
 * from the device module (loaded on demand, device-lazy.js): null until it
 * is loaded; exportsOfLoaded() waits for it.
 * @param {Calibration} cal
 * @returns {{ json: string, header: string | null, id: string | null }}
 */
export function exportsOf(cal) {
  const json = calibrationToJSON(cal);
  if (!device) return { json, header: null, id: null };
  const id = device.calibrationId(cal);
  return { json, header: device.calibrationHeaderFile(cal, { id }), id };
}

/**
 * exportsOf() with the device module loaded first: the header and the id are there.
 * @param {Calibration} cal @returns {Promise<{ json: string, header: string, id: string }>}
 */
export async function exportsOfLoaded(cal) {
  const dev = await loadDevice();
  const id = dev.calibrationId(cal);
  return { json: calibrationToJSON(cal), header: dev.calibrationHeaderFile(cal, { id }), id };
}

/** Offers `text` (or a Blob) as a file download. @param {string} name @param {string | Blob} text @param {string} [type] */
export function download(name, text, type) {
  const url = URL.createObjectURL(text instanceof Blob ? text : new Blob([text], { type }));
  const a = Object.assign(document.createElement('a'), { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}
