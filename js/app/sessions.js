// Which session the page shows, and the changes to it that can be undone:
// a new session (New session, Set list, an import or a file opened into a
// new session) and Redo of one azimuth. The previous samples come back
// bit for bit with Undo.
import { CaptureSession, SESSION_DEFAULTS } from '../src/capture/index.js';
import { $, $as, state, blocked } from './page.js';
import { plural } from './text.js';
import { report, setAction } from './status.js';
import { schedule, rebuildTable } from './render.js';
import { forgetBounds } from './plots.js';
import { startSaver, stopSaver, saveNow } from './saving.js';
import { offerUndo } from './undo.js';
import { stopSources, pauseAtTurn, resumeAfterTurn } from './capture-control.js';

/** @typedef {import('./session-internals').AppSession} AppSession */
/** @typedef {import('../capture.d.ts').CaptureSessionEventMap} SessionEvents */

/**
 * Session options from the URL: ?cap=N lowers the sample cap (to try
 * what happens at the cap without a 50 MB file).
 */
const urlCap = Number(new URLSearchParams(location.search).get('cap'));
const capOptions = Number.isSafeInteger(urlCap) && urlCap > 0 ? { maxTotalSamples: urlCap, maxSamplesPerAzimuth: Math.min(SESSION_DEFAULTS.maxSamplesPerAzimuth, urlCap) } : {};
/** @type {(options?: Partial<import('../capture.d.ts').CaptureSessionOptions>) => AppSession} */
export const freshSession = (options = {}) => new CaptureSession(state.magcal, { ...capOptions, ...options });

/** Attaches the page to a (new or restored) session; the old one is closed unless kept for an Undo. */
/** @param {AppSession} s @param {{ closeOld?: boolean }} [options] */
export function useSession(s, { closeOld = true } = {}) {
  stopSaver();
  if (closeOld && state.session && state.session !== s) state.session.close();
  state.session = s;
  window.magcalApp.session = s;
  for (const type of ['samples', 'coverage', 'change', 'calibrated']) s.addEventListener(type, schedule);
  s.addEventListener('azimuth', onAzimuth);
  // The figures keep each azimuth's bounding box as samples arrive.
  s.addEventListener('change', (/** @type {SessionEvents['change']} */ e) => e.detail.reason === 'discard' && forgetBounds());
  s.addEventListener('turn', (/** @type {SessionEvents['turn']} */ e) => {
    if (s !== state.session) return;
    const here = e.detail.azimuthDeg === s.currentAzimuthDeg;
    // While an import adds samples every set's coverage would be measured
    // here (missingAzimuths), a long task: its end reports instead.
    if (state.importJob) return;
    const missing = s.missingAzimuths();
    const hint = !here ? '' : missing.length === 0 ? ' — every azimuth has a complete turn: press C to calibrate' : ` — press N for the next azimuth (still needed: ${missing.map((a) => `${a}°`).join(', ')})`;
    setAction(`Turn ${e.detail.turns} complete at ${e.detail.azimuthDeg}°${hint}.`, 'ok', 'azimuth');
    if (here) pauseAtTurn(e.detail.azimuthDeg);
  });
  if (!state.restorePending) startSaver();
  $as('azimuth-list', HTMLInputElement).value = s.azimuthsDeg.join(', ');
  $as('turn-selection', HTMLSelectElement).value = s.options.turnSelection;
  // The report's option controls show this session's options (a restored one keeps its own).
  const defaults = state.magcal.defaultOptions();
  for (const sel of /** @type {NodeListOf<HTMLSelectElement>} */ (document.querySelectorAll('#method-form select[data-option]'))) {
    const option = /** @type {'method' | 'fit' | 'kForm' | 'bias'} */ (sel.dataset.option); // the markup's four
    sel.value = s.options.calibrateOptions[option] ?? defaults[option];
  }
  if (state.focusAz !== null && !s.azimuthsDeg.includes(state.focusAz)) state.focusAz = null;
  rebuildTable();
  schedule();
}

/** Statuses about the previous azimuth stop being true when it changes; a capture paused at a full turn records again. */
/** @param {SessionEvents['azimuth']} e */
function onAzimuth(e) {
  resumeAfterTurn(e.detail.azimuthDeg);
  if ($('action-status').dataset.until === 'azimuth') setAction('');
  if ($('source-status').dataset.kind === 'turn' && state.simulator) report('ok', `Simulating at ${e.detail.azimuthDeg}° (100 Hz).`);
  schedule();
}

/** Discards an azimuth to capture it again; Undo brings its samples back. */
/** @param {number} az */
export function redoAzimuth(az) {
  if (blocked()) return;
  const s = state.session;
  const old = s.samples(az);
  const selection = /** @type {import('./session-internals').SessionSet} */ (s.sets.get(az)).selection; // samples(az) threw for an azimuth not in the list
  s.redo(az);
  state.simulator?.restart(az);
  setAction(`Capturing ${az}° again.`, 'ok', 'azimuth');
  if (old.x.length === 0) return;
  offerUndo(`Azimuth ${az}°: ${plural(old.x.length, 'sample')} discarded to capture it again.`, () => {
    if (s !== state.session) return;
    // Samples captured there since the Redo are set aside, not lost: one more Undo step.
    const since = s.samples(az);
    s.discard(az);
    s.addSamples({ x: old.x, y: old.y, t: old.t, azimuthDeg: new Float64Array(old.x.length).fill(az) });
    if (selection !== 'all') s.selectTurns(az, selection);
    s.flushCoverage();
    setAction(`Undone: the ${plural(old.x.length, 'sample')} at ${az}° are back.`, 'ok', 'azimuth');
    if (since.x.length) offerUndo(`Azimuth ${az}°: the ${plural(since.x.length, 'sample')} captured after the Redo were set aside.`, () => {
      if (s !== state.session) return;
      s.discard(az);
      s.addSamples({ x: since.x, y: since.y, t: since.t, azimuthDeg: new Float64Array(since.x.length).fill(az) });
      s.flushCoverage();
      setAction(`Undone: the ${plural(since.x.length, 'sample')} captured at ${az}° after the Redo are back.`, 'ok', 'azimuth');
    });
  });
}

/** Replaces the session; the previous one can be brought back with Undo. */
/** @param {AppSession} next @param {string} [text] */
export function replaceSession(next, text) {
  const old = state.session;
  stopSources();
  useSession(next, { closeOld: false });
  saveNow();
  if (old.totalSamples === 0) return old.close();
  offerUndo(text ?? `New session started; the previous one (${plural(old.totalSamples, 'sample')}) can be brought back.`, () => {
    stopSources();
    useSession(old);
    saveNow();
    setAction(`Undone: the previous session (${plural(old.totalSamples, 'sample')}) is back.`, 'ok');
  }, () => old !== state.session && old.close());
}

/** A new, empty session with the given options (the azimuth list) and the page's turn choice. */
/** @param {Partial<import('../capture.d.ts').CaptureSessionOptions>} options */
export function newSession(options) {
  replaceSession(freshSession({ ...options, turnSelection: /** @type {'all' | 'one'} */ ($as('turn-selection', HTMLSelectElement).value) }));
}
