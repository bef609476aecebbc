// The page's view of the session, redrawn at most once per animation
// frame: the coverage table, the legend, the report and the exports, then
// the figures over the next two frames. Events from the table and legend
// are handled in app.js.
import { drawAll, colour } from './plots.js';
import { renderReport, exportsOf, exportsOfLoaded } from './report.js';
import { $, $as, $within, state } from './page.js';
import { plural } from './text.js';
import { setAction, showError } from './status.js';

/** @typedef {import('./session-internals').AppSession} AppSession */

/** The four figures' canvases, by figure name. */
export const canvases = {
  raw: $as('plot-raw', HTMLCanvasElement), centres: $as('plot-centres', HTMLCanvasElement),
  translated: $as('plot-translated', HTMLCanvasElement), calibrated: $as('plot-calibrated', HTMLCanvasElement),
};
/** @typedef {keyof typeof canvases} FigureName */
const button = (/** @type {string} */ id) => $as(id, HTMLButtonElement);
let frameQueued = false;
let tableDirty = true;

/** Asks for a redraw in the next animation frame (many calls, one redraw). */
export function schedule() {
  if (frameQueued) return;
  frameQueued = true;
  requestAnimationFrame(() => {
    frameQueued = false;
    render();
  });
}

/** The table's rows are built again on the next redraw (a new session or azimuth list). */
export function rebuildTable() {
  tableDirty = true;
}

function render() {
  const session = state.session;
  if (state.importJob?.adding) {
    // While an import adds samples: counts only (coverage is measured at its end).
    for (const tr of $as('coverage-body', HTMLTableSectionElement).rows) {
      const n = session.sets.get(Number(tr.dataset.az))?.count ?? 0;
      tr.dataset.samples = String(n);
      $within(tr, '.numbers').textContent = `${plural(n, 'sample')} (importing…)`;
    }
    $('total').textContent = plural(session.totalSamples, 'sample');
    return;
  }
  renderCoverage(session);
  renderLegend(session);
  // The figures in the next two frames, two at a time: the page, four
  // canvases of 800,000 samples and the report in one frame were a task
  // of 50-150 ms (layout, drawing and the canvases' commit).
  requestAnimationFrame(() => {
    drawFigures(['raw', 'centres']);
    requestAnimationFrame(() => drawFigures(['translated', 'calibrated']));
  });
  const missing = session.missingAzimuths();
  button('calibrate').disabled = !!state.calibrating || !!state.importJob;
  // A heading that cannot be reached need not block the others.
  const complete = session.azimuthsDeg.length - missing.length;
  $('calibrate-subset').hidden = missing.length === 0 || complete < 2;
  button('calibrate-subset').disabled = button('calibrate').disabled;
  if (missing.length && complete >= 2) $('calibrate-subset').textContent = `Calibrate without ${missing.length > 3 ? `${missing.length} azimuths` : missing.map((a) => `${a}°`).join(', ')} (${complete} of ${session.azimuthsDeg.length})`;
  $('missing').textContent = missing.length ? `Still needed: a full turn at ${missing.map((a) => `${a}°`).join(', ')}.` : 'Every azimuth has a complete turn: press C to calibrate.';
  $('total').textContent = plural(session.totalSamples, 'sample');
  renderCalibration(session);
  if ($('action-status').dataset.until === 'calibration' && !session.calibrationCurrent)
    setAction('The samples changed since the last calibration: calibrate again (C).', 'warn');
}

const drawFigures = (/** @type {FigureName[]} */ figures) => drawAll(canvases, state.session, state.magcal, { unit: state.unit, focus: state.focusAz, figures });

/**
 * The report and the export texts, rewritten only when the calibration (or the unit) changes.
 * @param {AppSession} session
 */
function renderCalibration(session) {
  const unit = state.unit;
  const passDeg = $as('pass-deg', HTMLInputElement);
  const rev = session.calibration ? `${session.calibrationRevision}${session.calibrationCurrent}${unit}${passDeg.value}` : '';
  if (session.calibration && $('report').dataset.revision !== rev) {
    $('report').dataset.revision = rev;
    renderReport($('report'), session.calibration, session.calibrationCurrent, unit, { bands: state.magcal.limits().gradeBandDeg, passDeg: Number(passDeg.value) || NaN });
    const ex = exportsOf(session.calibration);
    $('export-json').textContent = ex.json;
    $('export-header').textContent = ex.header ?? '';
    if (ex.header === null) {
      // The C header needs the device module: loaded now, the first time a calibration is shown.
      const cal = session.calibration;
      exportsOfLoaded(cal).then((e) => { if ($('report').dataset.revision === rev && session.calibration === cal) $('export-header').textContent = e.header; }, (e) => showError(e));
    }
    for (const id of ['download-json', 'download-header', 'send-open', 'live-start', 'print-certificate']) button(id).disabled = false;
  } else if (!session.calibration && $('report').dataset.revision !== 'none') {
    renderReport($('report'), null, false);
    $('report').dataset.revision = 'none';
    $('export-json').textContent = $('export-header').textContent = '';
    for (const id of ['download-json', 'download-header', 'send-open', 'live-start', 'print-certificate']) button(id).disabled = true;
  }
}

/**
 * The coverage table: one row per azimuth with a bar, numbers and actions.
 * @param {AppSession} session
 */
function renderCoverage(session) {
  const body = $as('coverage-body', HTMLTableSectionElement);
  const cov = session.coverage();
  if (tableDirty || body.rows.length !== cov.length) {
    body.innerHTML = '';
    cov.forEach((c, i) => {
      const tr = body.insertRow();
      const a = c.azimuthDeg;
      tr.dataset.az = String(a);
      const key = i < 9 ? ` (key ${i + 1})` : '';
      tr.innerHTML = `<th scope="row"><button type="button" class="az" title="Capture at ${a}°, appending${key}">
        <span class="swatch" style="background:${colour(i, cov.length)}"></span><span class="visually-hidden">Capture at </span>${a}°</button></th>
        <td class="bar-cell"><div class="bar" role="progressbar" aria-valuemin="0" aria-valuemax="360" aria-label="Coverage at ${a}°"><div class="fill"></div></div></td>
        <td class="numbers"></td>
        <td class="use-cell"><select class="sel" aria-label="Turns used at ${a}°"><option value="all">all turns</option><option value="0">turn 1</option><option value="1">turn 2</option><option value="2">turn 3</option></select></td>
        <td class="redo-cell"><button type="button" class="redo" title="Discard the samples at ${a}° and capture again (can be undone)">Redo<span class="visually-hidden"> azimuth ${a}°</span></button></td>`;
    });
    tableDirty = false;
  }
  cov.forEach((c, i) => {
    const tr = body.rows[i];
    const done = c.turns >= 1;
    tr.classList.toggle('current', c.azimuthDeg === session.currentAzimuthDeg);
    tr.classList.toggle('done', done);
    Object.assign(tr.dataset, { samples: String(c.samples), turns: String(c.turns), covered: c.coveredDeg.toFixed(1) });
    const bar = $within(tr, '.bar');
    bar.setAttribute('aria-valuenow', c.coveredDeg.toFixed(0));
    bar.setAttribute('aria-valuetext', `${c.coveredDeg.toFixed(0)}° of 360° covered`);
    $within(bar, '.fill').style.width = `${(100 * c.coveredDeg) / 360}%`;
    $within(tr, '.numbers').textContent = c.samples === 0 ? 'no samples'
      : `${c.coveredDeg.toFixed(0)}° covered · gap ${c.largestGapDeg.toFixed(0)}° · ${plural(c.turns, 'turn')} · ${plural(c.samples, 'sample')}`;
    $within(tr, '.sel', HTMLSelectElement).value = String(c.selection);
  });
  $('current').textContent = `${session.currentAzimuthDeg}°`;
}

/**
 * Legend buttons: one per azimuth; pressing one highlights it in every figure.
 * @param {AppSession} session
 */
function renderLegend(session) {
  const el = $('legend');
  const key = `${session.azimuthsDeg.join(',')}|${state.focusAz}`;
  if (el.dataset.key === key) return;
  el.dataset.key = key;
  el.innerHTML = '';
  session.azimuthsDeg.forEach((a, i) => {
    const b = document.createElement('button');
    b.type = 'button';
    b.setAttribute('aria-pressed', String(state.focusAz === a));
    b.dataset.az = String(a);
    b.innerHTML = `<span class="swatch" style="background:${colour(i, session.azimuthsDeg.length)}"></span>${a}°<span class="visually-hidden"> highlighted in the figures</span>`;
    el.append(b);
  });
}
