// The actions a button and a single key share, and the single-key
// shortcuts: ignored while typing, while a dialog or the restore offer is
// open, and when turned off (WCAG 2.1.4; the choice is kept).
import { exportsOf, exportsOfLoaded, download } from './report.js';
import { $, $as, state, prefs, blocked } from './page.js';
import { redoAzimuth } from './sessions.js';
import { doCalibrate } from './calibrate.js';
import { doConnect, toggleSimulate } from './capture-control.js';

export const actions = {
  next: () => !blocked() && state.session.nextAzimuth(),
  previous: () => !blocked() && state.session.previousAzimuth(),
  redo: () => redoAzimuth(state.session.currentAzimuthDeg),
  calibrate: doCalibrate,
  json: () => state.session.calibration && download('magcal-calibration.json', exportsOf(state.session.calibration).json, 'application/json'),
  header: () => state.session.calibration && exportsOfLoaded(state.session.calibration).then((e) => download('magcal_calibration.h', e.header, 'text/x-c')),
};

let shortcutsOn = prefs.get('shortcuts', 'on') !== 'off';

/** @param {boolean} on */
function setShortcuts(on) {
  shortcutsOn = on;
  prefs.set('shortcuts', on ? 'on' : 'off');
  $as('shortcuts-enabled', HTMLInputElement).checked = on;
  $('keys-help').classList.toggle('off', !on);
  $('keys-help').setAttribute('aria-label', on ? $('keys-help').textContent : 'Single-key shortcuts are off');
}

/** @param {KeyboardEvent} e */
function onKey(e) {
  if (!shortcutsOn || e.ctrlKey || e.metaKey || e.altKey || e.defaultPrevented || blocked()) return;
  const t = /** @type {HTMLElement} */ (e.target);
  if (t.closest?.('select, textarea, [contenteditable="true"]')) return;
  if (t.tagName === 'INPUT' && !['checkbox', 'radio', 'file', 'button'].includes(/** @type {HTMLInputElement} */ (t).type)) return;
  const session = state.session;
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

/** Listens for the keys, with the checkbox that turns them off. */
export function wireShortcuts() {
  setShortcuts(shortcutsOn);
  const box = $as('shortcuts-enabled', HTMLInputElement);
  box.addEventListener('change', () => setShortcuts(box.checked));
  document.addEventListener('keydown', onKey);
}
