// The calibration page: a capture session wired to the controls, the
// coverage table, the figures, the report and browser storage. Nothing is
// lost without the user's say: a stored capture blocks capturing until the
// user decides (restore.js), imports are previewed and confirmed
// (import-flow.js), Redo and New session can be undone (sessions.js,
// undo.js), and a session can be exported and opened as a file
// (session-files.js). This file is the page's steps; each module holds one
// idea.
import { createMagcal } from '../src/index.web.js';
import { exportsOf } from './report.js';
import { parserOptions } from './sources.js';
import { createLiveCheck } from './live-check.js';
import { createSendDialog } from './device-send.js';
import { $, $as, state, prefs, blocked, sourceForm } from './page.js';
import { showError, setAction } from './status.js';
import description from '../src/generated/description.js';
import { schedule } from './render.js';
import { store, saveOnPagehide, startSaver, stopSaver, saveNow } from './saving.js';
import { claimWriter, takeOver, showNotWriter } from './writer-lock.js';
import { settleUndo, doUndo } from './undo.js';
import { freshSession, useSession, newSession, redoAzimuth } from './sessions.js';
import { exportSession, openSessionFile, exportSamplesCsv } from './session-files.js';
import { exportBatchSummary } from './batch-summary.js';
import { findStored, offerRestore } from './restore.js';
import { openImport, remap, runImport, closeImportDialog, cancelImport } from './import-flow.js';
import { cancelCalibration, doCalibrate } from './calibrate.js';
import { doConnect, disconnect, toggleSimulate, takePort, givePort, useLiveCheck, togglePause } from './capture-control.js';
import { actions, wireShortcuts } from './shortcuts.js';
import { wireFigures } from './figure-controls.js';
import { registerOffline } from './offline.js';
import { wireCertificate } from './certificate.js';

// 1. The wasm core. The simulator's module (a fifth of the bytes) is loaded
// when Simulate is first pressed, not at start.
state.magcal = await createMagcal({ simulator: 'onDemand' });

// 2. The live check and Send to device, which borrow the capture's port.
const liveEnv = {
  magcal: state.magcal, $, getSession: () => state.session, takePort, givePort,
  baudRate: () => Number(sourceForm().baud.value), parser: () => parserOptions(sourceForm()),
  calibrationId: () => exportsOf(calibrationShown()).id ?? 'of this session', focusBack: () => $('send-open').focus(), unit: () => state.unit,
};
const live = createLiveCheck(liveEnv);
const sender = createSendDialog(liveEnv);
useLiveCheck(live);
window.magcalApp = { magcal: state.magcal, session: null, store, live, sender };

/** The calibration shown (the live check and Send to device run only with one). */
function calibrationShown() {
  const cal = state.session.calibration;
  if (!cal) throw new Error('page: no calibration');
  return cal;
}

// 3. The controls.
const input = (/** @type {string} */ id) => $as(id, HTMLInputElement);
const select = (/** @type {string} */ id) => $as(id, HTMLSelectElement);
/** The element an event happened on, if it is an element (delegated clicks and changes). @param {Event} e */
const targetOf = (e) => (e.target instanceof Element ? e.target : null);

/** A hidden file input behind a button: `open(file)` with the picked file. @param {string} inputId @param {(file: File) => unknown} open */
function filePicker(inputId, open) {
  const el = input(inputId);
  el.addEventListener('change', () => {
    const file = el.files?.[0];
    el.value = '';
    if (file) open(file);
  });
}

// Source: serial port, simulator, CSV import (preview dialog, progress).
$('connect').addEventListener('click', doConnect);
$('disconnect').addEventListener('click', disconnect);
$('pause').addEventListener('click', togglePause);
input('stop-at-turn').checked = prefs.get('stopAtTurn', 'off') === 'on';
input('stop-at-turn').addEventListener('change', () => prefs.set('stopAtTurn', input('stop-at-turn').checked ? 'on' : 'off'));
$('simulate').addEventListener('click', toggleSimulate);
$('import-button').addEventListener('click', () => !blocked() && !state.importJob && $('import').click());
filePicker('import', openImport);
for (const id of ['map-x', 'map-y', 'map-azimuth', 'map-time']) $(id).addEventListener('change', () => remap().catch(showError));
$('import-confirm').addEventListener('click', () => runImport().catch(showError));
$('import-cancel').addEventListener('click', closeImportDialog);
$('import-dialog').addEventListener('cancel', () => setTimeout(() => $('import-button').focus()));
$('import-stop').addEventListener('click', cancelImport);
select('unit').value = state.unit;
select('unit').addEventListener('change', () => {
  state.unit = select('unit').value;
  prefs.set('unit', state.unit);
  schedule();
});

// Capture: the coverage table's buttons, the azimuth list, calibrate.
$('coverage-body').addEventListener('click', (e) => {
  const b = targetOf(e)?.closest('button');
  const a = Number(b?.closest('tr')?.dataset.az);
  if (b?.classList.contains('az')) !blocked() && state.session.append(a);
  else if (b?.classList.contains('redo')) redoAzimuth(a);
});
$('coverage-body').addEventListener('change', (e) => {
  const t = targetOf(e);
  if (!(t instanceof HTMLSelectElement) || !t.classList.contains('sel')) return;
  const v = t.value;
  state.session.selectTurns(Number(t.closest('tr')?.dataset.az), v === 'all' ? 'all' : Number(v));
});
$('next').addEventListener('click', actions.next);
$('previous').addEventListener('click', actions.previous);
$('redo-current').addEventListener('click', actions.redo);
$('calibrate').addEventListener('click', () => actions.calibrate());
$('calibrate-stop').addEventListener('click', cancelCalibration);
$('calibrate-subset').addEventListener('click', () => doCalibrate({ subset: true }));
$('azimuth-form').addEventListener('submit', (e) => {
  e.preventDefault();
  try {
    newSession({ azimuthsDeg: input('azimuth-list').value.split(/[\s,;]+/).filter(Boolean).map(Number) });
  } catch (err) {
    showError(err);
  }
});
$('turn-selection').addEventListener('change', () => {
  for (const a of state.session.azimuthsDeg) state.session.selectTurns(a, select('turn-selection').value === 'one' ? 0 : 'all');
});

// Sessions: new, export, open, undo.
$('new-session').addEventListener('click', () => !blocked() && newSession({ azimuthsDeg: state.session.azimuthsDeg }));
$('export-session').addEventListener('click', exportSession);
$('export-csv').addEventListener('click', () => exportSamplesCsv().catch(showError));
$('export-summary').addEventListener('click', exportBatchSummary);
$('save-export').addEventListener('click', exportSession);
$('open-session').addEventListener('click', () => $('open-session-file').click());
filePicker('open-session-file', openSessionFile);
$('undo').addEventListener('click', () => {
  doUndo();
  $('new-session').focus();
});
$('undo-last').addEventListener('click', () => {
  doUndo();
  if ($('undo-last').hidden) $('new-session').focus();
});
$('toast-close').addEventListener('click', settleUndo);

// Figures: the legend highlights an azimuth; zoom, PNG.
$('legend').addEventListener('click', (e) => {
  const b = targetOf(e)?.closest('button[data-az]');
  if (!(b instanceof HTMLElement)) return;
  const a = Number(b.dataset.az);
  state.focusAz = state.focusAz === a ? null : a;
  schedule();
  requestAnimationFrame(() => {
    const again = $('legend').querySelector(`button[data-az="${a}"]`);
    if (again instanceof HTMLElement) again.focus();
  });
});
wireFigures();

// Report: the method's options, from the core's option table (the
// generated description) and its defaults; a change needs a new Calibrate.
/** The defaults by option name. @type {Map<string, unknown>} */
const defaults = new Map(Object.entries(state.magcal.defaultOptions()));
for (const sel of document.querySelectorAll('#method-form select[data-option]')) {
  if (!(sel instanceof HTMLSelectElement)) continue;
  const spec = description.options.calibration.find((o) => o.js === sel.dataset.option);
  if (!spec) throw new Error(`page: no calibration option ${sel.dataset.option} in the core's table`);
  const shown = spec.choices.slice(0, spec.choices.length - spec.hiddenChoices);
  sel.innerHTML = shown.map((c) => `<option value="${c}">${c}${c === defaults.get(spec.js) ? ' (default)' : ''}</option>`).join('');
  sel.value = String(defaults.get(spec.js));
  sel.title = spec.summary;
  sel.addEventListener('change', () => {
    state.session.options.calibrateOptions = { ...state.session.options.calibrateOptions, [spec.js]: sel.value };
    setAction(`${spec.name} = ${sel.value}: press C to calibrate with it.`, 'warn', 'calibration');
  });
}
input('pass-deg').value = prefs.get('passDeg', '1');
input('pass-deg').addEventListener('change', () => {
  prefs.set('passDeg', input('pass-deg').value);
  schedule();
});

// Exports and the live check.
$('download-json').addEventListener('click', actions.json);
$('download-header').addEventListener('click', actions.header);
$('send-open').addEventListener('click', () => !blocked() && sender.open());
wireCertificate(live);
wireShortcuts();
saveOnPagehide();

// 4. A session: a new one, and the stored capture offered until the user
// chooses, in the one tab that writes it (writer-lock.js).
const OTHER_TAB = 'Another tab of this page is saving its session in this browser: this tab\'s samples are NOT saved here. Export them, or save this tab\'s session here instead (the other tab then stops saving).';
// The session is attached first (the page renders it while the lock is
// asked for); it is not saved before the answer (startSaver checks).
useSession(freshSession());
const writes = await claimWriter(() => {
  stopSaver();
  showNotWriter('Another tab took over saving in this browser: this tab\'s session is NOT saved any more. Export it, or take saving back.');
});
const found = writes ? findStored() : null;
if (!writes) {
  // What the writing tab keeps stored (its summary in localStorage), so this tab sees the session it would take over.
  const kept = store.peek();
  showNotWriter(kept ? `${OTHER_TAB} It keeps ${kept.totalSamples.toLocaleString('en-US')} samples at ${kept.withSamples.length} azimuths, last saved at ${new Date(kept.savedAt).toLocaleTimeString()}.` : OTHER_TAB);
  if (kept) $('save-status').dataset.storedSamples = String(kept.totalSamples);
}
else if (found) offerRestore(found);
else startSaver();
$('save-takeover').addEventListener('click', async () => {
  if (!(await takeOver())) return;
  state.notWriter = false;
  $('save-takeover').hidden = true;
  delete $('save-status').dataset.writer;
  startSaver();
  saveNow();
});
document.body.dataset.ready = 'true';

// 5. Offline from the next load on.
registerOffline();
