// The restore offer: a capture found in storage is offered in a modal
// dialog, and until the user chooses (restore it, keep both, discard it)
// nothing captures and nothing is saved over it.
import { download } from './report.js';
import { $, $as, state, yieldToPage } from './page.js';
import { plural } from './text.js';
import { setAction } from './status.js';
import { schedule } from './render.js';
import { store, startSaver, discardStored, noteStored, saveNow, sessionText, coverageInWorker, readColumns } from './saving.js';
import { useSession } from './sessions.js';
import { CaptureSession, SESSION_DEFAULTS } from '../src/capture/index.js';
import { idbGet, isMarker, BINARY_SCHEMA } from './idb.js';
import { restoreLabels } from './set-labels.js';

/** A summary of the stored capture, or null; call before the first session is attached. */
export function findStored() {
  const found = store.peek();
  state.restorePending = !!found;
  return found;
}

/**
 * The stored document: the magcal.session text in localStorage, or behind
 * its marker the IndexedDB record: the binary form (idb.js; its columns
 * read back as Float64Arrays in the session worker) or the previous form's text (a page before
 * the binary form wrote it: still read, and written again as binary).
 * @returns {Promise<{doc: string | null, binary: false, idb: boolean} | {doc: import('./session-internals').ColumnSessionDocument, binary: true, idb: true}>}
 */
async function storedDoc() {
  const text = localStorage.getItem(store.key);
  if (!isMarker(text)) return { doc: text, binary: false, idb: false };
  const big = await idbGet();
  if (typeof big === 'string') return { doc: big, binary: false, idb: true };
  if (big?.schema !== BINARY_SCHEMA) throw new Error('the saved capture is missing from IndexedDB');
  return { doc: await readColumns(big), binary: true, idb: true };
}

/** The caps of the page before 8 x 400,000 samples fitted: a session stored with them gets today's. */
const OLD_CAPS = { maxSamplesPerAzimuth: 200_000, maxTotalSamples: 1_000_000 };

async function loadStored() {
  // Marks for the tests and the docs' times: reading the store, then building the session.
  performance.mark('restore:read');
  const { doc, binary, idb } = await storedDoc();
  performance.measure('restore:read', 'restore:read');
  // Parsed here to bring the caps up to date; a damaged text goes on as it is (fromJSON names the fault).
  /** @type {string | null | {options?: Partial<import('../capture.d.ts').CaptureSessionOptions>}} */
  let d = doc;
  if (typeof doc === 'string') {
    try {
      d = JSON.parse(doc);
    } catch {
      d = doc;
    }
  }
  const o = typeof d === 'object' ? d?.options : null;
  if (d && typeof d === 'object' && o && o.maxSamplesPerAzimuth === OLD_CAPS.maxSamplesPerAzimuth && o.maxTotalSamples === OLD_CAPS.maxTotalSamples)
    d.options = { ...o, maxSamplesPerAzimuth: SESSION_DEFAULTS.maxSamplesPerAzimuth, maxTotalSamples: SESSION_DEFAULTS.maxTotalSamples };
  performance.mark('restore:build');
  // One azimuth per task (8 x 400,000 samples at once: the live fits' rebuild and the copies).
  // Null only if the store was emptied since the offer: fromJSON refuses it (SCHEMA_ERROR), as a damaged one.
  const session = await CaptureSession.fromJSONAsync(state.magcal, /** @type {string | object} */ (d), yieldToPage);
  performance.measure('restore:build', 'restore:build');
  // The coverage of a large azimuth (50-75 ms for 400,000 samples) in the worker, one azimuth after another.
  performance.mark('restore:coverage');
  for (const set of session.sets.values()) if (set.count >= 20_000) await coverageInWorker(set);
  performance.measure('restore:coverage', 'restore:coverage');
  restoreLabels(session);
  return { session, binary, idb };
}

/** @param {NonNullable<ReturnType<typeof findStored>>} found */
export function offerRestore(found) {
  state.restorePending = true;
  const dlg = $as('restore', HTMLDialogElement);
  const w = found.withSamples ?? [];
  const where = w.length === found.azimuths ? `${found.azimuths} azimuths` : `${w.length} of ${found.azimuths} azimuths${w.length ? ` (${w.map((a) => `${a}°`).join(', ')})` : ''}`;
  $('restore-text').textContent = `A capture saved at ${new Date(found.savedAt).toLocaleString()} holds ${found.totalSamples} samples at ${where}.`;
  const done = (/** @type {string} */ why) => {
    state.restorePending = false;
    dlg.close();
    startSaver();
    document.body.dataset.restore = why;
    schedule();
  };
  $('restore-yes').onclick = async () => {
    try {
      const { session, binary, idb } = await loadStored();
      useSession(session);
      // The binary form is what IndexedDB holds: the next save writes only
      // what changes. Any other stored form is written again now (a session
      // of the previous IndexedDB form becomes binary).
      if (binary) noteStored(session);
      done('restored');
      if (!binary && idb) saveNow();
      setAction(`Restored ${plural(state.session.totalSamples, 'sample')}; continue at ${state.session.currentAzimuthDeg}°.`, 'ok', 'azimuth');
    } catch (e) {
      done('failed');
      setAction(`The saved capture could not be restored (${/** @type {Error} */ (e).message}); it is kept in storage until a new capture is saved. Download it first with Export if you need it.`, 'error');
    }
    $('connect').focus();
  };
  $('restore-no').onclick = async () => {
    try {
      await discardStored();
      setAction('The saved capture was discarded.', 'ok');
    } catch (e) {
      setAction(`The saved capture's summary was discarded, its samples in IndexedDB not (${/** @type {Error} */ (e).message}).`, 'error');
    }
    done('discarded');
    $('connect').focus();
  };
  $('restore-both').onclick = async () => {
    // The stored capture as a magcal.session file: the text as stored, or
    // the binary form's session written as text (in the session worker).
    const file = await storedDoc().then(async ({ doc, binary }) => {
      if (!binary) return doc;
      const s = await CaptureSession.fromJSONAsync(state.magcal, doc, yieldToPage);
      try {
        return /** @type {Blob} */ (await sessionText(s, { blob: true }));
      } finally {
        s.close();
      }
    }).catch(() => null);
    if (file) download(`magcal-session-saved-${String(found.savedAt).replace(/[:.]/g, '-')}.json`, file, 'application/json');
    done('kept-both');
    setAction('The saved capture was downloaded as a magcal.session file (open it later with Open session…); this is a new session.', 'ok');
    $('connect').focus();
  };
  // Escape does not dismiss it: the choice matters.
  dlg.addEventListener('cancel', (e) => e.preventDefault());
  dlg.showModal();
  $('restore-yes').focus();
}
