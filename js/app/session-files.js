// A session as a file: Export session writes the magcal.session document
// (what `magcal capture --out` writes and `magcal verify` reads), Open
// session reads one into a new session (with Undo).
import { CaptureSession } from '../src/capture/index.js';
import { download } from './report.js';
import { $, state } from './page.js';
import { plural } from './text.js';
import { setAction } from './status.js';
import { toast } from './undo.js';
import { replaceSession } from './sessions.js';
import { sessionText } from './saving.js';

export async function exportSession() {
  const session = state.session;
  const stamp = new Date().toISOString().replace(/[:]/g, '-').replace(/\..*/, '');
  try {
    // Written in the session worker when large (25 M characters for 800,000 samples).
    download(`magcal-session-${stamp}.json`, await sessionText(session, { blob: true }), 'application/json');
    toast(`Session exported: ${plural(session.totalSamples, 'sample')} as a magcal.session file.`);
  } catch (e) {
    setAction(`The session could not be exported: ${e.message}`, 'error');
  }
}

export async function openSessionFile(file) {
  try {
    const next = CaptureSession.fromJSON(state.magcal, await file.text());
    replaceSession(next, `Opened ${file.name} (${plural(next.totalSamples, 'sample')}); the previous session can be brought back.`);
    setAction(`Opened ${file.name}: ${plural(next.totalSamples, 'sample')}; continue at ${next.currentAzimuthDeg}°.`, 'ok', 'azimuth');
  } catch (e) {
    setAction(`Could not open ${file.name}: ${e.message}`, 'error');
  }
  $('open-session').focus();
}
