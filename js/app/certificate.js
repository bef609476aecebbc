// The calibration certificate: one printable page (print stylesheet in
// style.css) that names the unit, the date, the library version and the
// inputs (SHA-256 of the samples as Export samples (CSV) writes them, below
// its comment line), and states K, b with its standard error, the predicted
// roll error, the grade with its bands, PASS/FAIL against the user's limit
// and, when the live check made one, the deviation card. Every number is
// the calibration's or the core's; this file only lays them out.
import { exportsOfLoaded, bandsText, passes } from './report.js';
import { samplesCsv } from './session-files.js';
import { $, $as, state } from './page.js';
import { escapeHtml as esc, plural } from './text.js';
import { setAction } from './status.js';

/** @typedef {import('../index.d.ts').Verification} Verification */

/** @param {number} v @param {number} d */
const fmt = (v, d) => (Number.isFinite(v) ? v.toFixed(d) : '—');
/** Four significant digits at least, as the report writes b. @param {number} v */
const fmtU = (v) => (Number.isFinite(v) ? (Math.abs(v) >= 1000 ? v.toFixed(1) : Number(v.toPrecision(4)).toString()) : '—');
const UNIT_ID = /^[A-Za-z0-9._\-/ ]{1,64}$/;

/** Lower-case hex SHA-256 of a Blob (Web Crypto). @param {Blob} blob */
async function sha256Hex(blob) {
  const digest = await crypto.subtle.digest('SHA-256', await blob.arrayBuffer());
  return Array.from(new Uint8Array(digest), (b) => b.toString(16).padStart(2, '0')).join('');
}

/** The package's version (package.json beside the page's folder; cached by the service worker). */
async function libraryVersion() {
  try {
    return String((await (await fetch(new URL('../package.json', import.meta.url))).json()).version);
  } catch {
    return 'unknown';
  }
}

/**
 * Everything the certificate states, gathered from the session, the calibration, the core's limits and the live check.
 * @param {import('./session-internals').AppSession} session one with a current calibration (printCertificate checks)
 * @param {Verification | null} card
 */
async function certificateFacts(session, card) {
  const cal = /** @type {import('../index.d.ts').CalibrationResult} */ (session.calibration);
  const r = cal.report;
  const limitDeg = Number($as('pass-deg', HTMLInputElement).value);
  const [sha256, version] = await Promise.all([samplesCsv(session).then((parts) => sha256Hex(new Blob(parts))), libraryVersion()]);
  return {
    unitId: $as('cert-unit-id', HTMLInputElement).value.trim(), date: new Date().toISOString().replace(/\.\d+Z$/, 'Z'), version, sha256,
    calibrationId: (await exportsOfLoaded(cal)).id, samples: session.totalSamples, azimuths: [...session.azimuthsDeg], used: r.azimuths.map((a) => (Number.isNaN(a.azimuthDeg) ? a.label : `${a.azimuthDeg}°`)),
    method: `${cal.options.method} / ${cal.options.fit} fit`, K: cal.K, b: cal.b, bStderr: r.bStderr, unit: state.unit,
    predictedDeg: r.predictedRollRmsDeg, grade: r.quality.grade, bands: bandsText(state.magcal.limits().gradeBandDeg),
    limitDeg, pass: passes(r, limitDeg), correction: cal.correction ?? null, card,
  };
}

/** The deviation card of the live check (degrees), or a line saying there is none. @param {Verification | null} card */
function cardHtml(card) {
  if (!card) return '<p id="cert-card" data-present="false">No verification against a reference in this session (the live check with a reference column makes one).</p>';
  const o = card.overall;
  const rows = card.card.map((c) => `<tr><td>${fmt(c.fromDeg, 0)}–${fmt(c.toDeg, 0)}</td><td>${c.count}</td><td>${c.count ? fmt(c.meanDeg, 3) : '—'}</td><td>${c.count ? fmt(c.rmsDeg, 3) : '—'}</td><td>${c.count ? fmt(c.maxDeg, 3) : '—'}</td></tr>`).join('');
  return `<div id="cert-card" data-present="true" data-rms="${o.rmsDeg}"><p>Verified against a reference: ${plural(card.samples, 'sample')}, mean offset ${fmt(o.meanDeg, 3)}°, RMS ${fmt(o.rmsDeg, 3)}°, max ${fmt(o.maxDeg, 3)}° (offset removed).</p>
    <table class="azimuth-report"><caption>Deviation card: error by calibrated roll</caption>
    <thead><tr><th scope="col">Roll (°)</th><th scope="col">Samples</th><th scope="col">Mean (°)</th><th scope="col">RMS (°)</th><th scope="col">Max (°)</th></tr></thead><tbody>${rows}</tbody></table></div>`;
}

/**
 * The certificate's markup: identification, inputs, calibration, verdict, verification.
 * @param {Awaited<ReturnType<typeof certificateFacts>>} f
 */
function certificateHtml(f) {
  const u = esc(f.unit);
  const verdict = f.pass === null ? 'no verdict (give a limit in degrees)' : `${f.pass ? 'PASS' : 'FAIL'}: predicted roll error ${fmt(f.predictedDeg, 3)}° ${f.pass ? '≤' : '>'} the limit of ${f.limitDeg}°`;
  return `<h1>Magnetometer calibration certificate</h1>
    <dl class="cert-facts">
      <dt>Unit</dt><dd id="cert-unit">${esc(f.unitId)}</dd>
      <dt>Date (UTC)</dt><dd id="cert-date">${esc(f.date)}</dd>
      <dt>Library</dt><dd id="cert-version">magcal ${esc(f.version)}</dd>
      <dt>Calibration id</dt><dd id="cert-id">${esc(f.calibrationId)}</dd>
      <dt>Inputs</dt><dd>${plural(f.samples, 'sample')} at ${f.azimuths.length} azimuths (${f.azimuths.map((a) => `${a}°`).join(', ')})</dd>
      <dt>Calibrated from</dt><dd id="cert-used">${esc(f.used.join(', '))}</dd>
      <dt>Inputs' SHA-256</dt><dd><code id="cert-sha256">${f.sha256}</code><br><span class="muted">of the samples as Export samples (CSV) writes them, from its header line azimuth_deg,x,y,t on</span></dd>
      <dt>Method</dt><dd>${esc(f.method)}</dd>
    </dl>
    <h2>Calibration: h = K (h<sub>m</sub> − b)</h2>
    <div class="kb">
      <div><h3>K (unitless)</h3><table class="matrix" id="cert-K"><tr><td>${fmt(f.K[0][0], 6)}</td><td>${fmt(f.K[0][1], 6)}</td></tr><tr><td>${fmt(f.K[1][0], 6)}</td><td>${fmt(f.K[1][1], 6)}</td></tr></table></div>
      <div><h3>b (${u})</h3><table class="matrix" id="cert-b"><tr><td>${fmtU(f.b[0])} ± ${fmtU(f.bStderr[0])}</td></tr><tr><td>${fmtU(f.b[1])} ± ${fmtU(f.bStderr[1])}</td></tr></table><p class="muted">± one standard error</p></div>
    </div>
    ${f.correction ? `<p id="cert-correction">Roll correction of order ${f.correction.order} carried (fitted against the reference).</p>` : ''}
    <h2>Result</h2>
    <dl class="cert-facts">
      <dt>Predicted roll error (RMS)</dt><dd id="cert-predicted">${fmt(f.predictedDeg, 3)}°</dd>
      <dt>Grade</dt><dd><span id="cert-grade" class="grade-letter">${esc(f.grade)}</span> <span class="muted" id="cert-bands">${esc(f.bands)}</span></dd>
      <dt>Verdict</dt><dd id="cert-verdict" class="verdict ${f.pass ? 'pass' : 'fail'}" data-pass="${f.pass}">${esc(verdict)}</dd>
    </dl>
    <h2>Verification</h2>
    ${cardHtml(f.card)}`;
}

/**
 * Print certificate: checks there is a current calibration and a unit id, fills the printable view, opens the print dialog.
 * @typedef {{ card(): Verification | null }} LiveCheck
 * @param {LiveCheck} live
 */
async function printCertificate(live) {
  const session = state.session;
  const unitId = $as('cert-unit-id', HTMLInputElement).value.trim();
  if (!session.calibration) return setAction('Calibrate first (C): the certificate states a calibration.', 'error');
  if (!session.calibrationCurrent) return setAction('The samples changed since this calibration: calibrate again (C) before printing its certificate.', 'error');
  if (!UNIT_ID.test(unitId)) return setAction(`Unit id: give 1 to 64 letters, digits, spaces or . _ - /, got '${unitId}'.`, 'error');
  const box = $('certificate');
  box.innerHTML = certificateHtml(await certificateFacts(session, live.card()));
  box.dataset.calibrationRevision = String(session.calibrationRevision);
  setAction(`Certificate of unit ${unitId} ready: printing (the print shows the certificate only).`, 'ok');
  window.print();
}

/** The Print certificate button; `live` is the live check (its deviation card, if any). @param {LiveCheck} live */
export function wireCertificate(live) {
  $('print-certificate').addEventListener('click', () => printCertificate(live).catch((/** @type {Error} */ e) => setAction(`The certificate could not be made: ${e.message}`, 'error')));
}
