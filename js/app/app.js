// The calibration page: wires a capture session to the controls, the
// coverage table, the plots, the report and browser storage. Nothing is
// lost without the user's say: a stored capture blocks capturing until the
// user decides, imports are previewed and confirmed, Redo and New session
// can be undone, and a session can be exported and opened as a file.
import { createMagcal, MagcalError } from '../src/index.web.js';
import { createCalibrationWorker } from '../src/worker.web.js';
import { CaptureSession, createSessionStore, autoSave } from '../src/capture/index.js';
import { drawAll, colour, figurePng, zoomFigure, resetZoom } from './plots.js';
import { renderReport, exportsOf, download } from './report.js';
import { connectSerial, startSimulator, parserOptions } from './sources.js';
import { previewFile, guessColumns, parseWholeFile, parserOptionsOf } from './importer.js';
import { createLiveCheck } from './live-check.js';
import { createSendDialog } from './device-send.js';

const $ = (id) => document.getElementById(id);
const form = $('source-form');
const canvases = { raw: $('plot-raw'), centres: $('plot-centres'), translated: $('plot-translated'), calibrated: $('plot-calibrated') };
const prefs = {
  get: (k, d) => { try { return localStorage.getItem(`magcal.pref.${k}`) ?? d; } catch { return d; } },
  set: (k, v) => { try { localStorage.setItem(`magcal.pref.${k}`, v); } catch { /* private mode: not persisted */ } },
};

/** "1 sample", "2 samples", "12,345 samples" (grouping from 10,000). */
export const num = (n) => (Math.abs(n) >= 10000 ? n.toLocaleString('en-US') : String(n));
export const plural = (n, one, many = `${one}s`) => `${num(n)} ${n === 1 ? one : many}`;
const MiB = (b) => (b < 1048576 ? `${Math.max(1, Math.round(b / 1024))} KB` : `${(b / 1048576).toFixed(b < 10485760 ? 1 : 0)} MB`);

const magcal = await createMagcal();
const store = createSessionStore();
/** @type {CaptureSession} */
let session;
let saver = null;
let capture = null;
let simulator = null;
let frameQueued = false;
let tableDirty = true;
/** True while the restore offer is open: nothing may capture or save. */
let restorePending = false;
let importJob = null;
let calibrating = null;
let focusAz = null;
let unit = prefs.get('unit', 'counts');
let shortcutsOn = prefs.get('shortcuts', 'on') !== 'off';
/**
 * Session options from the URL: ?cap=N lowers the sample cap (to try
 * what happens at the cap without a 50 MB file).
 */
const urlCap = Number(new URLSearchParams(location.search).get('cap'));
const capOptions = Number.isSafeInteger(urlCap) && urlCap > 0 ? { maxTotalSamples: urlCap, maxSamplesPerAzimuth: Math.min(200_000, urlCap) } : {};
const freshSession = (options = {}) => new CaptureSession(magcal, { ...capOptions, ...options });
/** Files imported into a session (name, size, date), to warn before a second import. */
const imported = new WeakMap();

/** The source status line; 'turn' news is cleared when the azimuth changes. */
function report(kind, text, state) {
  const el = $('source-status');
  if (kind === 'rejects') {
    $('reject-status').textContent = text;
    return;
  }
  el.textContent = text;
  el.className = `status status-${kind === 'turn' ? 'ok' : kind}`;
  el.dataset.kind = kind;
  if (state) el.dataset.state = state;
}

/**
 * The action status line. `until`: 'azimuth' clears it when the current
 * azimuth changes, 'calibration' rewrites it when the calibration goes stale.
 */
function setAction(text, kind = 'ok', until = '') {
  const el = $('action-status');
  el.textContent = text;
  el.className = text ? `status status-${kind}` : 'status';
  el.dataset.until = until;
}

function showError(e) {
  setAction(e instanceof MagcalError ? `${e.message} (${e.code})` : String(e?.message ?? e), 'error');
}

function saved(r) {
  const el = $('save-status');
  el.dataset.samples = String(r.samples);
  el.dataset.ok = String(r.ok);
  el.className = r.ok ? 'status status-ok' : 'status status-error';
  el.textContent = r.ok
    ? `Session saved in this browser: ${plural(r.samples, 'sample')} (${(r.chars / 1024).toFixed(0)} KiB) at ${new Date(r.savedAt).toLocaleTimeString()}.`
    : `${r.message[0].toUpperCase()}${r.message.slice(1)}.`;
  $('save-export').hidden = r.ok;
}

/**
 * localStorage holds about 5 M characters; a session's document is about
 * 32 characters a sample. Larger sessions are refused from the count alone,
 * without serialising megabytes every 300 ms.
 */
let nextSaveAt = 0;
let deferredSave = null;
let lastSave = null;
const sizedStore = {
  save(s) {
    const estimate = 32 * s.totalSamples + 4096;
    if (estimate > store.maxChars * 1.05)
      return { ok: false, reason: 'too-large', chars: estimate, samples: s.totalSamples,
        message: `the session (${plural(s.totalSamples, 'sample')}, about ${(estimate / 1e6).toFixed(1)} M characters) is larger than this browser's ${(store.maxChars / 1e6).toFixed(1)} M-character storage: it is NOT saved here, export it (Export session)` };
    // Serialising costs about 7 ms per 1,000 samples on the main thread:
    // a large session is saved at most 5 % of the time (a deferred save
    // runs later, and on pagehide at the latest).
    const now = performance.now();
    if (lastSave && now < nextSaveAt) {
      clearTimeout(deferredSave);
      deferredSave = setTimeout(() => { deferredSave = null; saver?.flush(); }, nextSaveAt - now);
      return lastSave;
    }
    const r = store.save(s);
    const cost = performance.now() - now;
    nextSaveAt = performance.now() + Math.max(0, 20 * cost - 300);
    lastSave = r;
    return r;
  },
};

function startSaver() {
  saver?.stop();
  saver = autoSave(session, sizedStore, { delayMs: 300, onResult: saved });
}

/** Attaches the page to a (new or restored) session; the old one is closed unless kept for an Undo. */
function useSession(s, { closeOld = true } = {}) {
  saver?.stop();
  saver = null;
  if (closeOld && session && session !== s) session.close();
  session = s;
  window.magcalApp.session = s;
  for (const type of ['samples', 'coverage', 'change', 'calibrated']) s.addEventListener(type, schedule);
  s.addEventListener('azimuth', onAzimuth);
  s.addEventListener('turn', (e) => {
    if (s !== session) return;
    const here = e.detail.azimuthDeg === s.currentAzimuthDeg;
    setAction(`Turn ${e.detail.turns} complete at ${e.detail.azimuthDeg}°${here ? ' — press N for the next azimuth' : ''}.`, 'ok', 'azimuth');
  });
  if (!restorePending) startSaver();
  $('azimuth-list').value = s.azimuthsDeg.join(', ');
  $('turn-selection').value = s.options.turnSelection;
  if (focusAz !== null && !s.azimuthsDeg.includes(focusAz)) focusAz = null;
  tableDirty = true;
  schedule();
}

/** Statuses about the previous azimuth stop being true when it changes. */
function onAzimuth(e) {
  if ($('action-status').dataset.until === 'azimuth') setAction('');
  if ($('source-status').dataset.kind === 'turn' && simulator) report('ok', `Simulating at ${e.detail.azimuthDeg}° (100 Hz).`);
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
  if (importJob?.adding) {
    // While an import adds samples: counts only (coverage is measured at its end).
    for (const tr of $('coverage-body').rows) {
      const n = session.sets.get(Number(tr.dataset.az))?.count ?? 0;
      tr.dataset.samples = String(n);
      tr.querySelector('.numbers').textContent = `${plural(n, 'sample')} (importing…)`;
    }
    $('total').textContent = plural(session.totalSamples, 'sample');
    return;
  }
  renderCoverage();
  renderLegend();
  drawAll(canvases, session, magcal, { unit, focus: focusAz });
  const missing = session.missingAzimuths();
  $('calibrate').disabled = !!calibrating || !!importJob;
  $('missing').textContent = missing.length ? `Still needed: a full turn at ${missing.map((a) => `${a}°`).join(', ')}.` : 'Every azimuth has a complete turn: press C to calibrate.';
  $('total').textContent = plural(session.totalSamples, 'sample');
  const rev = session.calibration ? `${session.calibrationRevision}${session.calibrationCurrent}${unit}` : '';
  if (session.calibration && $('report').dataset.revision !== rev) {
    $('report').dataset.revision = rev;
    renderReport($('report'), session.calibration, session.calibrationCurrent, unit);
    const ex = exportsOf(session.calibration);
    $('export-json').textContent = ex.json;
    $('export-header').textContent = ex.header;
    for (const id of ['download-json', 'download-header', 'send-open', 'live-start']) $(id).disabled = false;
  } else if (!session.calibration && $('report').dataset.revision !== 'none') {
    renderReport($('report'), null, false);
    $('report').dataset.revision = 'none';
    $('export-json').textContent = $('export-header').textContent = '';
    for (const id of ['download-json', 'download-header', 'send-open', 'live-start']) $(id).disabled = true;
  }
  if ($('action-status').dataset.until === 'calibration' && !session.calibrationCurrent)
    setAction('The samples changed since the last calibration: calibrate again (C).', 'warn');
}

/** The coverage table: one row per azimuth with a bar, numbers and actions. */
function renderCoverage() {
  const body = $('coverage-body');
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
      tr.querySelector('.az').addEventListener('click', () => !blocked() && session.append(a));
      tr.querySelector('.redo').addEventListener('click', () => redoAzimuth(a));
      tr.querySelector('.sel').addEventListener('change', (e) => session.selectTurns(a, e.target.value === 'all' ? 'all' : Number(e.target.value)));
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
    bar.setAttribute('aria-valuetext', `${c.coveredDeg.toFixed(0)}° of 360° covered`);
    bar.firstElementChild.style.width = `${(100 * c.coveredDeg) / 360}%`;
    tr.querySelector('.numbers').textContent = c.samples === 0 ? 'no samples'
      : `${c.coveredDeg.toFixed(0)}° covered · gap ${c.largestGapDeg.toFixed(0)}° · ${plural(c.turns, 'turn')} · ${plural(c.samples, 'sample')}`;
    tr.querySelector('.sel').value = String(c.selection);
  });
  $('current').textContent = `${session.currentAzimuthDeg}°`;
}

/** Legend buttons: one per azimuth; pressing one highlights it in every figure. */
function renderLegend() {
  const el = $('legend');
  const key = `${session.azimuthsDeg.join(',')}|${focusAz}`;
  if (el.dataset.key === key) return;
  el.dataset.key = key;
  el.innerHTML = '';
  session.azimuthsDeg.forEach((a, i) => {
    const b = document.createElement('button');
    b.type = 'button';
    b.setAttribute('aria-pressed', String(focusAz === a));
    b.dataset.az = String(a);
    b.innerHTML = `<span class="swatch" style="background:${colour(i, session.azimuthsDeg.length)}"></span>${a}°<span class="visually-hidden"> highlighted in the figures</span>`;
    b.addEventListener('click', () => {
      focusAz = focusAz === a ? null : a;
      schedule();
      requestAnimationFrame(() => el.querySelector(`button[data-az="${a}"]`)?.focus());
    });
    el.append(b);
  });
}

// ---- Undo -------------------------------------------------------------------

let undoable = null;
let toastTimer = null;

/** Shows `text` with an Undo button for 30 s; `commit` runs when it can no longer be undone. */
function offerUndo(text, undo, commit = () => {}) {
  settleUndo();
  undoable = { undo, commit };
  toast(text, true);
}

function toast(text, withUndo = false) {
  clearTimeout(toastTimer);
  $('toast-text').textContent = text;
  $('undo').hidden = !withUndo;
  $('toast-close').hidden = false;
  $('toast').classList.add('show');
  toastTimer = setTimeout(settleUndo, withUndo ? 30000 : 8000);
}

function settleUndo() {
  clearTimeout(toastTimer);
  if (undoable) undoable.commit();
  undoable = null;
  $('toast').classList.remove('show');
  $('toast-text').textContent = '';
  $('undo').hidden = $('toast-close').hidden = true;
}

function doUndo() {
  const u = undoable;
  undoable = null;
  settleUndo();
  if (u) u.undo();
}

/** Discards an azimuth to capture it again; Undo brings its samples back. */
function redoAzimuth(az) {
  if (blocked()) return;
  const s = session;
  const old = s.samples(az);
  const selection = s.sets.get(az).selection;
  s.redo(az);
  simulator?.restart(az);
  if (old.x.length === 0) return setAction(`Capturing ${az}° again.`, 'ok', 'azimuth');
  setAction(`Capturing ${az}° again.`, 'ok', 'azimuth');
  offerUndo(`Azimuth ${az}°: ${plural(old.x.length, 'sample')} discarded to capture it again.`, () => {
    if (s !== session) return;
    s.discard(az);
    s.addSamples({ x: old.x, y: old.y, t: old.t, azimuthDeg: new Float64Array(old.x.length).fill(az) });
    if (selection !== 'all') s.selectTurns(az, selection);
    s.flushCoverage();
    setAction(`Undone: the ${plural(old.x.length, 'sample')} at ${az}° are back.`, 'ok', 'azimuth');
  });
}

/** Replaces the session; the previous one can be brought back with Undo. */
function replaceSession(next, text) {
  const old = session;
  stopSources();
  useSession(next, { closeOld: false });
  saver?.flush();
  if (old.totalSamples === 0) return old.close();
  offerUndo(text ?? `New session started; the previous one (${plural(old.totalSamples, 'sample')}) can be brought back.`, () => {
    stopSources();
    useSession(old);
    saver?.flush();
    setAction(`Undone: the previous session (${plural(old.totalSamples, 'sample')}) is back.`, 'ok');
  }, () => old !== session && old.close());
}

function newSession(options) {
  replaceSession(freshSession({ ...options, turnSelection: $('turn-selection').value }));
}

// ---- Sources ----------------------------------------------------------------

/** Capture is blocked while the restore offer or an import is open. */
const blocked = () => restorePending || !!document.querySelector('dialog[open]');

function stopSources() {
  simulator?.stop();
  simulator = null;
  $('simulate').textContent = 'Simulate (S)';
  $('simulate').setAttribute('aria-pressed', 'false');
}

async function doConnect() {
  if (blocked()) return;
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
  if (blocked()) return;
  simulator = startSimulator(magcal, session, report);
  $('simulate').textContent = 'Stop simulating (S)';
  $('simulate').setAttribute('aria-pressed', 'true');
}

// ---- Import -----------------------------------------------------------------

let preview = null;

const fileKey = (f) => `${f.name}|${f.size}|${f.lastModified}`;

function fillSelect(sel, names, value, none) {
  sel.innerHTML = (none ? '<option value="-1">none</option>' : '<option value="-1">choose…</option>') +
    names.map((n, j) => `<option value="${j}">${j + 1}: ${escapeHtml(n)}</option>`).join('');
  sel.value = String(value);
}

const escapeHtml = (s) => String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);

function mappingFromDialog() {
  return { x: Number($('map-x').value), y: Number($('map-y').value), azimuth: Number($('map-azimuth').value), time: Number($('map-time').value) };
}

/** Fills the import dialog from a preview. */
function showPreview(p) {
  preview = p;
  const m = p.mapping;
  $('import-title').textContent = `Import ${p.file.name}`;
  const parsed = p.batch.count;
  const perByte = parsed / Math.max(1, p.previewBytes);
  const estimate = p.whole ? parsed : Math.round(perByte * p.file.size);
  $('import-summary').textContent = `${MiB(p.file.size)}; ${p.hasHeader ? `header: ${p.header.join(', ')}` : 'no header line'}; ` +
    `${plural(p.ncols, 'column')} separated by ${p.delimName}. ${p.whole ? 'The whole file' : 'The first part'} reads as ${plural(parsed, 'sample')}` +
    `${p.info.rejectedCount ? ` and ${plural(p.info.rejectedCount, 'unreadable line')}` : ''}${p.whole ? '' : `; about ${plural(estimate, 'sample')} in all`}.`;
  const warn = [];
  if (p.needsConfirm)
    warn.push(`This file has no header: check which columns hold x, y${m.azimuth >= 0 ? ', the azimuth' : ''} and the time. ` +
      'The choice below is a guess from the values (a column that only counts up is not x or y; without an azimuth column every row goes to the current azimuth).');
  const seen = imported.get(session)?.get(fileKey(p.file));
  if (seen) warn.push(`This file (same name, size and date) was already imported into this session at ${seen}: importing it again appends its samples twice.`);
  const budget = session.options.maxTotalSamples - session.totalSamples;
  if (estimate > budget) warn.push(`The session can take ${plural(Math.max(0, budget), 'more sample')} (its cap is ${plural(session.options.maxTotalSamples, 'sample')}): the import will stop there and say how much was left out.`);
  $('import-warning').hidden = warn.length === 0;
  $('import-warning').textContent = warn.join(' ');
  fillSelect($('map-x'), p.names, m.x, false);
  fillSelect($('map-y'), p.names, m.y, false);
  fillSelect($('map-azimuth'), p.names, m.azimuth, true);
  fillSelect($('map-time'), p.names, m.time, true);
  // The table: the raw first lines, the chosen columns marked.
  const role = (j) => [m.x === j && 'x', m.y === j && 'y', m.azimuth === j && 'azimuth', m.time === j && 'time'].filter(Boolean).join(', ');
  const table = $('import-preview');
  table.tHead.innerHTML = `<tr><th scope="col">line</th>${p.names.map((n, j) => `<th scope="col" class="${role(j) ? 'used' : ''}">${escapeHtml(n)}${role(j) ? ` → ${role(j)}` : ''}</th>`).join('')}</tr>`;
  const bad = new Set(p.info.rejected.map((r) => r.line));
  table.tBodies[0].innerHTML = p.rows.map((r) => `<tr><th scope="row">${r.line}</th>${p.names.map((_, j) =>
    `<td class="${bad.has(r.line) ? 'bad' : role(j) ? 'used' : ''}">${escapeHtml(r.fields[j] ?? '')}</td>`).join('')}</tr>`).join('');
  // The parser's own messages for lines it could not read.
  const probs = p.info.rejected.slice(0, 6).map((r) => `<li>line ${r.line}: ${escapeHtml(r.message)}</li>`).join('');
  $('import-problems').innerHTML = p.error ? `<p class="status status-error">${escapeHtml(p.error)}</p>`
    : p.info.rejectedCount ? `<p class="status ${parsed ? 'status-warn' : 'status-error'}">${plural(p.info.rejectedCount, 'line')} of the preview could not be read${parsed ? '' : ': nothing would be imported'}:</p><ul>${probs}</ul>` : '';
  const azimuths = m.azimuth >= 0 ? [...new Set(p.batch.azimuthDeg)].filter(Number.isFinite) : [];
  $('import-append-label').textContent = m.azimuth >= 0
    ? `appended to this session, each row at its own azimuth (${azimuths.slice(0, 8).map((a) => `${a}°`).join(', ')}${azimuths.length > 8 ? ', …' : ''})`
    : `appended to this session at the current azimuth, ${session.currentAzimuthDeg}°`;
  const ok = m.x >= 0 && m.y >= 0 && m.x !== m.y && parsed > 0;
  $('import-confirm').disabled = !ok;
  $('import-confirm').textContent = ok ? `Import ${p.whole ? '' : 'about '}${plural(estimate, 'sample')}` : 'Import';
}

async function openImport(file) {
  if (blocked() || importJob) return;
  performance.mark('import:picked');
  try {
    const parser = parserOptions(form);
    let p = await previewFile(magcal, file, { parser });
    if (p.needsConfirm) {
      const guess = guessColumns(p.dataRows, p.ncols);
      p = { ...(await previewFile(magcal, file, { parser, mapping: guess })), needsConfirm: true };
    }
    showPreview(p);
    performance.mark('import:preview');
    $('import-dialog').showModal();
    (p.needsConfirm ? $('map-x') : $('import-confirm').disabled ? $('import-cancel') : $('import-confirm')).focus();
  } catch (e) {
    report('error', `Could not read ${file.name}: ${e.message}`);
  }
}

async function remap() {
  const m = mappingFromDialog();
  const p = await previewFile(magcal, preview.file, { parser: parserOptions(form), mapping: m });
  showPreview({ ...p, needsConfirm: preview.needsConfirm });
}

function closeImportDialog() {
  $('import-dialog').close();
  $('import-button').focus();
}

/** Parses the confirmed file in a worker, then adds its samples in slices (the page keeps responding). */
async function runImport() {
  const p = preview;
  const m = mappingFromDialog();
  const replace = $('import-mode-replace').checked;
  performance.mark('import:confirmed');
  closeImportDialog();
  const target = replace ? freshSession({ azimuthsDeg: session.azimuthsDeg, turnSelection: session.options.turnSelection }) : session;
  if (!replace) stopSources();
  // No autosave while the samples go in (one save at the end).
  if (!replace) saver?.stop();
  const budget = target.options.maxTotalSamples - target.totalSamples;
  const run = $('import-run');
  run.hidden = false;
  const label = $('import-progress-label');
  const bar = $('import-progress');
  label.textContent = `Reading ${p.file.name}…`;
  bar.value = 0;
  let stop = false;
  const job = parseWholeFile(magcal, p.file, { parser: parserOptionsOf(m, parserOptions(form).delimiter), maxSamples: budget }, (done, total, samples) => {
    bar.value = done / total;
    label.textContent = `Reading ${p.file.name}: ${MiB(done)} of ${MiB(total)}, ${plural(samples, 'sample')}`;
  });
  importJob = { cancel: () => { stop = true; job.cancel(); } };
  schedule();
  let r;
  let added = 0;
  let addError = '';
  try {
    r = await job.promise;
    performance.mark('import:parsed');
    if (!r.cancelled && !stop && !r.error) {
      const c = r.columns;
      const useAz = m.azimuth >= 0, useT = m.time >= 0;
      // Bulk mode while adding: the live fit is refitted every 4,096
      // samples instead of after each one, and coverage (O(n) per call) is
      // computed once per azimuth at the end, so no slice blocks the page.
      const o = target.options;
      const keep = { refitEvery: o.refitEvery, coverageIntervalMs: o.coverageIntervalMs };
      o.refitEvery = Math.max(keep.refitEvery, 4096);
      o.coverageIntervalMs = 1e12;
      importJob.adding = true;
      const SLICE = 2048;
      let last = performance.now();
      try {
        for (let i = 0; i < r.samples && !stop; i += SLICE) {
          const j = Math.min(r.samples, i + SLICE);
          try {
            added += target.addSamples({ x: c.x.subarray(i, j), y: c.y.subarray(i, j), t: useT ? c.t.subarray(i, j) : undefined, azimuthDeg: useAz ? c.azimuthDeg.subarray(i, j) : undefined });
          } catch (e) {
            added += e.details?.accepted ?? 0;
            addError = e.message;
            break;
          }
          if (performance.now() - last > 25) {
            bar.value = j / r.samples;
            label.textContent = `Adding samples: ${num(j)} of ${num(r.samples)}`;
            await new Promise((res) => setTimeout(res, 0));
            last = performance.now();
          }
        }
      } finally {
        Object.assign(o, keep);
      }
      performance.mark('import:added');
      label.textContent = 'Fitting and measuring coverage…';
      for (const a of target.azimuthsDeg) {
        const set = target.sets.get(a);
        if (set.count >= 6) set.refit();
        set.coverageAt = -1;
        target.updateCoverage(set, true);
        await new Promise((res) => setTimeout(res, 0));
      }
      performance.mark('import:coverage');
    }
  } catch (e) {
    r = { error: e.message, rejected: [], rejectedCount: 0 };
  } finally {
    importJob = null;
    run.hidden = true;
    if (!replace && !restorePending && target === session) {
      startSaver();
      nextSaveAt = 0;
      if (added) saver.flush();
    }
  }
  const name = p.file.name;
  if (r.cancelled || (stop && added === 0)) {
    if (replace) target.close();
    report('info', `Import of ${name} cancelled: nothing was added.`);
  } else {
    if (added > 0) {
      if (!imported.has(target)) imported.set(target, new Map());
      imported.get(target).set(fileKey(p.file), new Date().toLocaleTimeString());
    }
    if (replace && added > 0) replaceSession(target, `Imported ${name} into a new session; the previous one can be brought back.`);
    else if (replace) target.close();
    reportImport(name, r, added, addError, stop, m, target);
  }
  schedule();
  $('import-button').focus();
}

/** The import's outcome with the parser's own messages: nothing dropped silently. */
function reportImport(name, r, added, addError, stopped, m, target) {
  const parts = [];
  const where = m.azimuth >= 0 ? 'at the azimuths of its rows' : `at ${target.currentAzimuthDeg}°`;
  parts.push(added ? `Imported ${plural(added, 'sample')} from ${name} ${where}` : `Nothing imported from ${name}`);
  if (stopped) parts.push('(cancelled part-way: the samples added so far are kept)');
  const lines = [];
  if (r.error) lines.push(`The parser stopped: ${r.error}`);
  if (r.capMessage) lines.push(`Stopped at the session's cap of ${plural(target.options.maxTotalSamples, 'sample')} (parser: ${r.capMessage}); ${plural(r.linesNotRead, 'more line')} of the file ${r.linesNotRead === 1 ? 'was' : 'were'} not imported.`);
  if (addError) lines.push(`Not all samples were added: ${addError}.`);
  if (r.rejectedCount) lines.push(`${plural(r.rejectedCount, 'line')} could not be read and ${r.rejectedCount === 1 ? 'was' : 'were'} skipped.`);
  const kind = added === 0 ? 'error' : lines.length ? 'warn' : 'ok';
  const first = r.rejected?.[0];
  report(kind, `${parts.join(' ')}.${lines.length ? ` ${lines[0]}` : ''}${!added && first && !r.error ? ` Line ${first.line}: ${first.message}` : ''}`, kind === 'error' ? 'import-failed' : 'imported');
  const list = (r.rejected ?? []).slice(0, 10).map((x) => `<li>line ${x.line}: ${escapeHtml(x.message)}</li>`).join('');
  $('import-report').innerHTML = lines.length > 1 || r.rejectedCount
    ? `<details${added ? '' : ' open'}><summary>What was left out of ${escapeHtml(name)}</summary>${lines.map((l) => `<p>${escapeHtml(l)}</p>`).join('')}` +
      (list ? `<ul>${list}</ul>${r.rejectedCount > 10 ? `<p>… and ${plural(r.rejectedCount - 10, 'more line')} (${r.rejected.length < r.rejectedCount ? 'not all kept in detail' : 'same kinds'}).</p>` : ''}` : '') + '</details>'
    : '';
}

// ---- Calibrate (in a worker) ------------------------------------------------

let calWorker = null;

async function doCalibrate() {
  if (blocked() || calibrating || importJob) return;
  // What selectedSets() does, one azimuth per task (copies of 100,000
  // samples each are a few ms apiece; all at once they were one long task).
  const s = session;
  if (s.missingAzimuths().length) {
    try {
      s.selectedSets();
    } catch (e) {
      return showError(e);
    }
  }
  calibrating = { cancel: () => {} };
  const rev = s.revision;
  const sets = [];
  for (const a of s.azimuthsDeg) {
    sets.push({ azimuthDeg: a, ...s.sets.get(a).selected() });
    await new Promise((r) => setTimeout(r, 0));
  }
  if (s !== session) return void (calibrating = null);
  const n = sets.reduce((a, x) => a + x.x.length, 0);
  performance.mark('calibrate:sets');
  let cancel;
  const cancelled = new Promise((_, reject) => (cancel = () => reject(Object.assign(new Error('cancelled'), { cancelled: true }))));
  calibrating = { cancel };
  $('calibrate-stop').hidden = false;
  setAction(`Calibrating from ${plural(n, 'sample')}…`, 'ok');
  schedule();
  try {
    let cal;
    try {
      // Started from this folder, so the service worker serves it offline too.
      calWorker ??= createCalibrationWorker({ workerUrl: new URL('./calibration-worker.js', import.meta.url) });
    } catch {
      calWorker = null;
    }
    if (calWorker) cal = await Promise.race([calWorker.calibrate(sets, s.options.calibrateOptions), cancelled]);
    else cal = s.magcal.calibrate(sets, s.options.calibrateOptions);
    performance.mark('calibrate:result');
    if (s !== session) return;
    const current = s.revision === rev;
    s.calibration = cal;
    s.changed('calibrated');
    s.calibrationRevision = current ? s.revision : rev;
    s.emit('calibrated', { calibration: cal });
    setAction(`Calibrated from ${plural(n, 'sample')} at ${plural(s.azimuthsDeg.length, 'azimuth')}.`, 'ok', 'calibration');
    $('report').scrollIntoView({ block: 'nearest' });
  } catch (e) {
    if (e.cancelled) {
      calWorker?.terminate();
      calWorker = null;
      setAction('Calibration cancelled.', 'warn');
    } else showError(e);
  } finally {
    calibrating = null;
    $('calibrate-stop').hidden = true;
    schedule();
  }
}

// ---- Sessions as files -------------------------------------------------------

function exportSession() {
  const stamp = new Date().toISOString().replace(/[:]/g, '-').replace(/\..*/, '');
  download(`magcal-session-${stamp}.json`, JSON.stringify(session), 'application/json');
  toast(`Session exported: ${plural(session.totalSamples, 'sample')} as a magcal.session file.`);
}

async function openSessionFile(file) {
  try {
    const next = CaptureSession.fromJSON(magcal, await file.text());
    replaceSession(next, `Opened ${file.name} (${plural(next.totalSamples, 'sample')}); the previous session can be brought back.`);
    setAction(`Opened ${file.name}: ${plural(next.totalSamples, 'sample')}; continue at ${next.currentAzimuthDeg}°.`, 'ok', 'azimuth');
  } catch (e) {
    setAction(`Could not open ${file.name}: ${e.message}`, 'error');
  }
  $('open-session').focus();
}

// ---- Wiring ------------------------------------------------------------------

const actions = {
  next: () => !blocked() && session.nextAzimuth(),
  previous: () => !blocked() && session.previousAzimuth(),
  redo: () => redoAzimuth(session.currentAzimuthDeg),
  calibrate: doCalibrate,
  json: () => session.calibration && download('magcal-calibration.json', exportsOf(session.calibration).json, 'application/json'),
  header: () => session.calibration && download('magcal_calibration.h', exportsOf(session.calibration).header, 'text/x-c'),
};

function setShortcuts(on) {
  shortcutsOn = on;
  prefs.set('shortcuts', on ? 'on' : 'off');
  $('shortcuts-enabled').checked = on;
  $('keys-help').classList.toggle('off', !on);
  $('keys-help').setAttribute('aria-label', on ? $('keys-help').textContent : 'Single-key shortcuts are off');
}

/** Single-key shortcuts: not while typing, in a dialog, or when turned off (WCAG 2.1.4). */
function onKey(e) {
  if (!shortcutsOn || e.ctrlKey || e.metaKey || e.altKey || e.defaultPrevented || blocked()) return;
  const t = /** @type {HTMLElement} */ (e.target);
  if (t.closest?.('select, textarea, [contenteditable="true"]')) return;
  if (t.tagName === 'INPUT' && !['checkbox', 'radio', 'file', 'button'].includes(/** @type {HTMLInputElement} */ (t).type)) return;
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
}

// ---- The port shared by capture, live check and Send to device ---------------

/** A port no one reads (given back by the live check or Send while nothing else ran). */
let idlePort = null;
let resumeMode = 'none';
/** Closes whatever reads the port (capture or live check); resolves to the port or null. */
async function takePort() {
  if (live.running) {
    resumeMode = 'live';
    return live.stop({ resume: false });
  }
  if (capture && !capture.closed) {
    resumeMode = 'capture';
    const port = capture.port;
    await capture.close();
    $('disconnect').disabled = true;
    return port;
  }
  resumeMode = 'none';
  const p = idlePort;
  idlePort = null;
  return p;
}
/** Gives a port back to what read it before takePort(). */
async function givePort(port) {
  const mode = resumeMode;
  resumeMode = 'none';
  idlePort = port;
  if (mode === 'live') return live.start();
  if (mode === 'capture') {
    idlePort = null;
    capture = await connectSerial(session, form, report, port);
    $('disconnect').disabled = !capture;
    capture?.done.then(() => ($('disconnect').disabled = true));
  }
}
const liveEnv = { magcal, $, getSession: () => session, takePort, givePort, baudRate: () => Number(form.baud.value), parser: () => parserOptions(form),
  calibrationId: () => exportsOf(session.calibration).id, focusBack: () => $('send-open').focus() };
const live = createLiveCheck(liveEnv);
const sender = createSendDialog(liveEnv);

function wire() {
  $('send-open').addEventListener('click', () => !blocked() && sender.open());
  $('connect').addEventListener('click', doConnect);
  $('disconnect').addEventListener('click', () => capture?.close());
  $('simulate').addEventListener('click', toggleSimulate);
  $('import-button').addEventListener('click', () => !blocked() && !importJob && $('import').click());
  $('import').addEventListener('change', (e) => {
    const file = e.target.files[0];
    e.target.value = '';
    if (file) openImport(file);
  });
  for (const id of ['map-x', 'map-y', 'map-azimuth', 'map-time']) $(id).addEventListener('change', () => remap().catch(showError));
  $('import-confirm').addEventListener('click', () => runImport().catch(showError));
  $('import-cancel').addEventListener('click', closeImportDialog);
  $('import-dialog').addEventListener('cancel', () => setTimeout(() => $('import-button').focus()));
  $('import-stop').addEventListener('click', () => importJob?.cancel());
  $('next').addEventListener('click', actions.next);
  $('previous').addEventListener('click', actions.previous);
  $('redo-current').addEventListener('click', actions.redo);
  $('calibrate').addEventListener('click', actions.calibrate);
  $('calibrate-stop').addEventListener('click', () => calibrating?.cancel());
  $('download-json').addEventListener('click', actions.json);
  $('download-header').addEventListener('click', actions.header);
  $('new-session').addEventListener('click', () => !blocked() && newSession({ azimuthsDeg: session.azimuthsDeg }));
  $('export-session').addEventListener('click', exportSession);
  $('save-export').addEventListener('click', exportSession);
  $('open-session').addEventListener('click', () => $('open-session-file').click());
  $('open-session-file').addEventListener('change', (e) => {
    const file = e.target.files[0];
    e.target.value = '';
    if (file) openSessionFile(file);
  });
  $('undo').addEventListener('click', () => {
    doUndo();
    $('new-session').focus();
  });
  $('toast-close').addEventListener('click', settleUndo);
  $('azimuth-form').addEventListener('submit', (e) => {
    e.preventDefault();
    try {
      const list = $('azimuth-list').value.split(/[\s,;]+/).filter(Boolean).map(Number);
      newSession({ azimuthsDeg: list });
    } catch (err) {
      showError(err);
    }
  });
  $('turn-selection').addEventListener('change', (e) => {
    for (const a of session.azimuthsDeg) session.selectTurns(a, e.target.value === 'one' ? 0 : 'all');
  });
  $('unit').value = unit;
  $('unit').addEventListener('change', (e) => {
    unit = e.target.value;
    prefs.set('unit', unit);
    schedule();
  });
  setShortcuts(shortcutsOn);
  $('shortcuts-enabled').addEventListener('change', (e) => setShortcuts(e.target.checked));
  for (const b of document.querySelectorAll('button.png'))
    b.addEventListener('click', async () => {
      const blob = await figurePng($(b.dataset.canvas), session);
      const url = URL.createObjectURL(blob);
      const a = Object.assign(document.createElement('a'), { href: url, download: `magcal-${b.dataset.canvas}.png` });
      document.body.append(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(url), 1000);
    });
  // Zoom: the buttons under a figure, Ctrl + wheel (or a trackpad pinch)
  // around the pointer, a double click back to the whole figure.
  for (const b of document.querySelectorAll('button.zoom'))
    b.addEventListener('click', () => {
      zoomFigure($(b.dataset.canvas), Number(b.dataset.factor));
      schedule();
    });
  for (const c of Object.values(canvases)) {
    c.addEventListener('wheel', (e) => {
      if (!e.ctrlKey) return;
      e.preventDefault();
      const r = c.getBoundingClientRect();
      zoomFigure(c, e.deltaY < 0 ? 1.25 : 0.8, e.clientX - r.left, e.clientY - r.top);
      schedule();
    }, { passive: false });
    c.addEventListener('dblclick', () => {
      resetZoom(c);
      schedule();
    });
  }
  document.addEventListener('keydown', onKey);
  // Canvases follow their CSS size (and the device pixel ratio).
  new ResizeObserver(() => schedule()).observe($('plot-raw'));
  // A reload or a closed tab: save what the debounce has not written yet.
  addEventListener('pagehide', () => {
    if (!saver || !(saver.pending || deferredSave)) return;
    nextSaveAt = 0;
    saver.flush();
  });
}

/**
 * Offers a session found in storage in a modal dialog: until the user
 * chooses, nothing captures and nothing is saved over it.
 */
function offerRestore(found) {
  restorePending = true;
  const dlg = $('restore');
  $('restore-text').textContent = `A capture saved at ${new Date(found.savedAt).toLocaleString()} holds ${found.totalSamples} samples at ${found.azimuths} azimuths.`;
  const done = (why) => {
    restorePending = false;
    dlg.close();
    startSaver();
    document.body.dataset.restore = why;
    schedule();
  };
  $('restore-yes').onclick = () => {
    try {
      const s = store.load(magcal);
      useSession(s);
      done('restored');
      setAction(`Restored ${plural(session.totalSamples, 'sample')}; continue at ${session.currentAzimuthDeg}°.`, 'ok', 'azimuth');
    } catch (e) {
      done('failed');
      setAction(`The saved capture could not be restored (${e.message}); it is kept in storage until a new capture is saved. Download it first with Export if you need it.`, 'error');
    }
    $('connect').focus();
  };
  $('restore-no').onclick = () => {
    store.clear();
    done('discarded');
    setAction('The saved capture was discarded.', 'ok');
    $('connect').focus();
  };
  $('restore-both').onclick = () => {
    const text = localStorage.getItem(store.key);
    if (text) download(`magcal-session-saved-${String(found.savedAt).replace(/[:.]/g, '-')}.json`, text, 'application/json');
    done('kept-both');
    setAction('The saved capture was downloaded as a magcal.session file (open it later with Open session…); this is a new session.', 'ok');
    $('connect').focus();
  };
  // Escape does not dismiss it: the choice matters.
  dlg.addEventListener('cancel', (e) => e.preventDefault());
  dlg.showModal();
  $('restore-yes').focus();
}

window.magcalApp = { magcal, session: null, store, live, sender };
wire();
const found = store.peek();
restorePending = !!found;
useSession(freshSession());
if (found) offerRestore(found);
document.body.dataset.ready = 'true';
// Offline after one load: the service worker caches the page, the package
// and the wasm, under the package's version (?nosw turns it off).
if ('serviceWorker' in navigator && !new URLSearchParams(location.search).has('nosw')) {
  fetch(new URL('../package.json', import.meta.url)).then((r) => r.json())
    .then((pkg) => navigator.serviceWorker.register(new URL(`./sw.js?v=${encodeURIComponent(pkg.version)}`, import.meta.url)))
    .then(() => navigator.serviceWorker.ready).then(() => (document.body.dataset.offline = 'ready'))
    .catch((e) => { document.body.dataset.offline = `unavailable: ${e.message}`; });
}
