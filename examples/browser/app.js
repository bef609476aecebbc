// The calibration page: wires a capture session to the controls, the
// coverage table, the plots, the report and browser storage.
import { createMagcal, MagcalError } from '../../js/src/index.web.js';
import { CaptureSession, createSessionStore, autoSave } from '../../js/src/capture/index.js';
import { drawAll, colour } from './plots.js';
import { renderReport, exportsOf, download } from './report.js';
import { connectSerial, startSimulator, importCsv } from './sources.js';

const $ = (id) => document.getElementById(id);
const form = $('source-form');
const canvases = { raw: $('plot-raw'), centres: $('plot-centres'), translated: $('plot-translated'), calibrated: $('plot-calibrated') };

const magcal = await createMagcal();
const store = createSessionStore();
/** @type {CaptureSession} */
let session;
let saver = null;
let capture = null;
let simulator = null;
let frameQueued = false;
let tableDirty = true;

/** One status line per kind of news; errors are announced to screen readers. */
function report(kind, text, state) {
  const el = $('source-status');
  el.textContent = text;
  el.className = `status status-${kind}`;
  if (state) el.dataset.state = state;
  if (kind === 'rejects') {
    $('reject-status').textContent = text;
    el.className = 'status status-ok';
    el.textContent = $('source-status').dataset.last ?? '';
  } else el.dataset.last = text;
}

function showError(e) {
  $('action-status').textContent = e instanceof MagcalError ? `${e.message} (${e.code})` : String(e?.message ?? e);
  $('action-status').className = 'status status-error';
}

function saved(r) {
  const el = $('save-status');
  el.dataset.samples = String(r.samples);
  el.dataset.ok = String(r.ok);
  el.className = r.ok ? 'status status-ok' : 'status status-error';
  el.textContent = r.ok
    ? `Session saved in this browser: ${r.samples} samples (${(r.chars / 1024).toFixed(0)} KiB) at ${new Date(r.savedAt).toLocaleTimeString()}.`
    : r.message;
}

/** Attaches the page to a (new or restored) session. */
function useSession(s) {
  saver?.stop();
  session?.close();
  session = s;
  window.magcalApp.session = s;
  for (const type of ['samples', 'coverage', 'azimuth', 'change', 'calibrated']) s.addEventListener(type, schedule);
  s.addEventListener('turn', (e) => {
    $('action-status').textContent = `Turn ${e.detail.turns} complete at ${e.detail.azimuthDeg}°${e.detail.azimuthDeg === s.currentAzimuthDeg ? ' — press N for the next azimuth' : ''}.`;
    $('action-status').className = 'status status-ok';
  });
  saver = autoSave(s, store, { delayMs: 300, onResult: saved });
  $('azimuth-list').value = s.azimuthsDeg.join(', ');
  $('turn-selection').value = s.options.turnSelection;
  tableDirty = true;
  schedule();
}

function schedule() {
  if (frameQueued) return;
  frameQueued = true;
  requestAnimationFrame(() => {
    frameQueued = false;
    render();
  });
}

function render() {
  renderCoverage();
  drawAll(canvases, session, magcal);
  const missing = session.missingAzimuths();
  $('calibrate').disabled = false;
  $('missing').textContent = missing.length ? `Still needed: a full turn at ${missing.map((a) => `${a}°`).join(', ')}.` : 'Every azimuth has a complete turn: press C to calibrate.';
  $('total').textContent = `${session.totalSamples} samples`;
  if (session.calibration && $('report').dataset.revision !== String(session.calibrationRevision) + session.calibrationCurrent) {
    $('report').dataset.revision = String(session.calibrationRevision) + session.calibrationCurrent;
    renderReport($('report'), session.calibration, session.calibrationCurrent);
    const ex = exportsOf(session.calibration);
    $('export-json').textContent = ex.json;
    $('export-header').textContent = ex.header;
    for (const id of ['download-json', 'download-header']) $(id).disabled = false;
  } else if (!session.calibration) {
    renderReport($('report'), null, false);
    $('report').dataset.revision = '';
    $('export-json').textContent = $('export-header').textContent = '';
    for (const id of ['download-json', 'download-header']) $(id).disabled = true;
  }
}

/** The coverage table: one row per azimuth with a bar, numbers and actions. */
function renderCoverage() {
  const body = $('coverage-body');
  const cov = session.coverage();
  if (tableDirty || body.rows.length !== cov.length) {
    body.innerHTML = '';
    cov.forEach((c, i) => {
      const tr = body.insertRow();
      tr.dataset.az = String(c.azimuthDeg);
      tr.innerHTML = `<th scope="row"><button type="button" class="az" title="Capture at this azimuth (key ${i + 1})">
        <span class="swatch" style="background:${colour(i, cov.length)}"></span>${c.azimuthDeg}°</button></th>
        <td class="bar-cell"><div class="bar" role="progressbar" aria-valuemin="0" aria-valuemax="360" aria-label="Coverage at ${c.azimuthDeg}°"><div class="fill"></div></div></td>
        <td class="numbers"></td>
        <td><select class="sel" aria-label="Turns used at ${c.azimuthDeg}°"><option value="all">all turns</option><option value="0">turn 1</option><option value="1">turn 2</option><option value="2">turn 3</option></select></td>
        <td><button type="button" class="redo" title="Discard and capture again">Redo</button></td>`;
      tr.querySelector('.az').addEventListener('click', () => session.append(c.azimuthDeg));
      tr.querySelector('.redo').addEventListener('click', () => session.redo(c.azimuthDeg));
      tr.querySelector('.sel').addEventListener('change', (e) => session.selectTurns(c.azimuthDeg, e.target.value === 'all' ? 'all' : Number(e.target.value)));
    });
    tableDirty = false;
  }
  cov.forEach((c, i) => {
    const tr = body.rows[i];
    const done = c.turns >= 1;
    tr.classList.toggle('current', c.azimuthDeg === session.currentAzimuthDeg);
    tr.classList.toggle('done', done);
    Object.assign(tr.dataset, { samples: String(c.samples), turns: String(c.turns), covered: c.coveredDeg.toFixed(1) });
    const bar = tr.querySelector('.bar');
    bar.setAttribute('aria-valuenow', c.coveredDeg.toFixed(0));
    bar.firstElementChild.style.width = `${(100 * c.coveredDeg) / 360}%`;
    tr.querySelector('.numbers').textContent = c.samples === 0 ? 'no samples'
      : `${c.coveredDeg.toFixed(0)}° covered · gap ${c.largestGapDeg.toFixed(0)}° · ${c.turns} turn${c.turns === 1 ? '' : 's'} · ${c.samples} samples`;
    tr.querySelector('.sel').value = String(c.selection);
  });
  const cur = session.currentAzimuthDeg;
  $('current').textContent = `${cur}°`;
}

function doCalibrate() {
  try {
    session.calibrate();
    $('action-status').textContent = `Calibrated from ${session.totalSamples} samples at ${session.azimuthsDeg.length} azimuths.`;
    $('action-status').className = 'status status-ok';
    $('report').scrollIntoView({ block: 'nearest' });
  } catch (e) {
    showError(e);
  }
}

function stopSources() {
  simulator?.stop();
  simulator = null;
  $('simulate').textContent = 'Simulate (S)';
  $('simulate').setAttribute('aria-pressed', 'false');
}

async function doConnect() {
  stopSources();
  if (capture && !capture.closed) await capture.close();
  try {
    capture = await connectSerial(session, form, report);
  } catch (e) {
    report('error', `Could not open the port: ${e.message}`);
  }
  $('disconnect').disabled = !capture;
  capture?.done.then(() => ($('disconnect').disabled = true));
}

function toggleSimulate() {
  if (simulator) return stopSources();
  simulator = startSimulator(magcal, session, report);
  $('simulate').textContent = 'Stop simulating (S)';
  $('simulate').setAttribute('aria-pressed', 'true');
}

const actions = {
  next: () => session.nextAzimuth(),
  previous: () => session.previousAzimuth(),
  redo: () => session.redo(session.currentAzimuthDeg),
  calibrate: doCalibrate,
  json: () => session.calibration && download('magcal-calibration.json', exportsOf(session.calibration).json, 'application/json'),
  header: () => session.calibration && download('magcal_calibration.h', exportsOf(session.calibration).header, 'text/x-c'),
};

function wire() {
  $('connect').addEventListener('click', doConnect);
  $('disconnect').addEventListener('click', () => capture?.close());
  $('simulate').addEventListener('click', toggleSimulate);
  $('import').addEventListener('change', async (e) => {
    const file = e.target.files[0];
    if (file) await importCsv(file, session, form, report).catch(showError);
    e.target.value = '';
  });
  $('next').addEventListener('click', actions.next);
  $('previous').addEventListener('click', actions.previous);
  $('redo-current').addEventListener('click', actions.redo);
  $('calibrate').addEventListener('click', actions.calibrate);
  $('download-json').addEventListener('click', actions.json);
  $('download-header').addEventListener('click', actions.header);
  $('new-session').addEventListener('click', () => {
    if (session.totalSamples && !confirm('Start a new session? The current samples are discarded.')) return;
    newSession();
  });
  $('azimuth-form').addEventListener('submit', (e) => {
    e.preventDefault();
    try {
      const list = $('azimuth-list').value.split(/[\s,;]+/).filter(Boolean).map(Number);
      if (session.totalSamples && !confirm('Changing the azimuth list starts a new session. Continue?')) return;
      newSession({ azimuthsDeg: list });
    } catch (err) {
      showError(err);
    }
  });
  $('turn-selection').addEventListener('change', (e) => {
    for (const a of session.azimuthsDeg) session.selectTurns(a, e.target.value === 'one' ? 0 : 'all');
  });
  document.addEventListener('keydown', (e) => {
    if (e.ctrlKey || e.metaKey || e.altKey || e.target.closest('input, select, textarea')) return;
    const k = e.key.toLowerCase();
    const digit = /^[1-9]$/.test(k) ? Number(k) - 1 : -1;
    if (digit >= 0 && digit < session.azimuthsDeg.length) session.append(session.azimuthsDeg[digit]);
    else if (k === 'n' || k === 'arrowright') actions.next();
    else if (k === 'p' || k === 'arrowleft') actions.previous();
    else if (k === 'r') actions.redo();
    else if (k === 'c') actions.calibrate();
    else if (k === 's') toggleSimulate();
    else if (k === 'k') doConnect();
    else if (k === 'e') actions.json();
    else if (k === 'h') actions.header();
    else return;
    e.preventDefault();
  });
  // A reload or a closed tab: save what the debounce has not written yet.
  addEventListener('pagehide', () => saver?.pending && saver.flush());
}

function newSession(options) {
  stopSources();
  useSession(new CaptureSession(magcal, { ...options, turnSelection: $('turn-selection').value }));
  saver.flush();
}

/** Offers a session found in storage; a damaged one is reported, not thrown. */
function offerRestore() {
  const found = store.peek();
  if (!found) return;
  const banner = $('restore');
  banner.hidden = false;
  $('restore-text').textContent = `A capture saved at ${new Date(found.savedAt).toLocaleString()} holds ${found.totalSamples} samples at ${found.azimuths} azimuths.`;
  $('restore-yes').onclick = () => {
    try {
      stopSources();
      useSession(store.load(magcal));
      $('action-status').textContent = `Restored ${session.totalSamples} samples; continue at ${session.currentAzimuthDeg}°.`;
      $('action-status').className = 'status status-ok';
    } catch (e) {
      showError(e);
    }
    banner.hidden = true;
  };
  $('restore-no').onclick = () => {
    store.clear();
    banner.hidden = true;
  };
  $('restore-yes').focus();
}

window.magcalApp = { magcal, session: null, store };
wire();
const found = store.peek();
// Keep the stored capture until the user decides: a fresh session is only saved once it changes.
session = null;
useSession(new CaptureSession(magcal));
if (found) offerRestore();
document.body.dataset.ready = 'true';
