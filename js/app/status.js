// The page's status lines: the source line (what the port, the simulator or
// an import did), the action line (what the last button did, cleared when
// it stops being true) and the save line (where the session is kept).
import { MagcalError } from '../src/index.web.js';
import { $ } from './page.js';
import { plural } from './text.js';

/**
 * The source status line; 'turn' news is cleared when the azimuth changes.
 * @param {'ok' | 'info' | 'warn' | 'error' | 'turn' | 'rejects'} kind
 * @param {string} text
 * @param {string} [state] the source's state (data-state), if it changed
 */
export function report(kind, text, state) {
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
 * @param {string} text
 * @param {'ok' | 'info' | 'warn' | 'error'} [kind]
 * @param {'' | 'azimuth' | 'calibration'} [until]
 */
export function setAction(text, kind = 'ok', until = '') {
  const el = $('action-status');
  el.textContent = text;
  el.className = text ? `status status-${kind}` : 'status';
  el.dataset.until = until;
}

/** @param {unknown} e what was thrown */
export function showError(e) {
  setAction(e instanceof MagcalError ? `${e.message} (${e.code})` : String(/** @type {{ message?: unknown } | null | undefined} */ (e)?.message ?? e), 'error');
}

/**
 * The save line after each save (or refusal), with the export button when it failed.
 * @param {import('../capture.d.ts').SaveResult & { where?: string }} r
 */
export function saved(r) {
  const el = $('save-status');
  el.dataset.samples = String(r.samples);
  el.dataset.ok = String(r.ok);
  el.className = r.ok ? 'status status-ok' : 'status status-error';
  el.textContent = r.ok
    ? `Session saved in this browser: ${plural(r.samples, 'sample')} (${(r.chars / 1024).toFixed(0)} KiB${r.where ? `, ${r.where}` : ''}) at ${new Date(r.savedAt).toLocaleTimeString()}.`
    : `${r.message[0].toUpperCase()}${r.message.slice(1)}.`;
  $('save-export').hidden = r.ok;
}
