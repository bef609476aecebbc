// A session as a file: Export session writes the magcal.session document
// (what `magcal capture --out` writes and `magcal verify` reads), Open
// session reads one into a new session (with Undo).
import { CaptureSession } from '../src/capture/index.js';
import { download } from './report.js';
import { $, state, yieldToPage } from './page.js';
import { plural } from './text.js';
import { setAction } from './status.js';
import { toast } from './undo.js';
import { replaceSession } from './sessions.js';
import { sessionText } from './saving.js';

/** @typedef {import('./session-internals').AppSession} AppSession */

export async function exportSession() {
  const session = state.session;
  const stamp = new Date().toISOString().replace(/[:]/g, '-').replace(/\..*/, '');
  try {
    // Written in the session worker when large (25 M characters for 800,000 samples).
    download(`magcal-session-${stamp}.json`, /** @type {Blob} */ (await sessionText(session, { blob: true })), 'application/json');
    toast(`Session exported: ${plural(session.totalSamples, 'sample')} as a magcal.session file.`);
  } catch (e) {
    setAction(`The session could not be exported: ${/** @type {Error} */ (e).message}`, 'error');
  }
}

/**
 * The samples as CSV lines (azimuth_deg,x,y,t, every sample, numbers
 * written so they read back to the same double): what the native CLI reads
 * too, and what the certificate's SHA-256 is taken over. The magcal.session
 * document is one JSON line longer than the parsers' line limit (4096
 * bytes, a core rule kept), which only the Node CLI reads. Built an azimuth
 * slice at a time so a large session does not block the page.
 * @param {AppSession} session
 * @returns {Promise<string[]>} the header line, then slices of rows
 */
export async function samplesCsv(session) {
  const parts = ['azimuth_deg,x,y,t\n'];
  const SLICE = 20000;
  for (const a of session.azimuthsDeg) {
    const s = session.set(a);
    const x = s.x.view(), y = s.y.view(), t = s.t.view();
    for (let i = 0; i < s.count; i += SLICE) {
      const end = Math.min(s.count, i + SLICE);
      const rows = /** @type {string[]} */ (new Array(end - i));
      for (let j = i; j < end; j++) rows[j - i] = `${a},${x[j]},${y[j]},${t[j]}`;
      parts.push(`${rows.join('\n')}\n`);
      await yieldToPage();
    }
  }
  return parts;
}

/** Export samples (CSV): the lines of samplesCsv under a comment naming the export. */
export async function exportSamplesCsv() {
  const session = state.session;
  const stamp = new Date().toISOString().replace(/[:]/g, '-').replace(/\..*/, '');
  const comment = `# magcal page export ${new Date().toISOString()}: ${session.totalSamples} samples at ${session.azimuthsDeg.length} azimuths` +
    `${session.options.turnSelection === 'one' ? '; the page calibrates from one turn per azimuth, this file holds all of them' : ''}\n`;
  download(`magcal-samples-${stamp}.csv`, new Blob([comment, ...(await samplesCsv(session))], { type: 'text/csv' }), 'text/csv');
  toast(`Samples exported: ${plural(session.totalSamples, 'sample')} as CSV (azimuth_deg,x,y,t), read by magcal calibrate (native and Node).`);
}

/** @param {File} file */
export async function openSessionFile(file) {
  try {
    const next = CaptureSession.fromJSON(state.magcal, await file.text());
    replaceSession(next, `Opened ${file.name} (${plural(next.totalSamples, 'sample')}); the previous session can be brought back.`);
    setAction(`Opened ${file.name}: ${plural(next.totalSamples, 'sample')}; continue at ${next.currentAzimuthDeg}°.`, 'ok', 'azimuth');
  } catch (e) {
    setAction(`Could not open ${file.name}: ${/** @type {Error} */ (e).message}`, 'error');
  }
  $('open-session').focus();
}
