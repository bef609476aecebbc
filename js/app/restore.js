// The restore offer: a capture found in storage is offered in a modal
// dialog, and until the user chooses (restore it, keep both, discard it)
// nothing captures and nothing is saved over it.
import { download } from './report.js';
import { $, $as, state } from './page.js';
import { plural } from './text.js';
import { setAction } from './status.js';
import { schedule } from './render.js';
import { store, startSaver, discardStored } from './saving.js';
import { useSession } from './sessions.js';
import { CaptureSession } from '../src/capture/index.js';
import { idbGet, isMarker } from './idb.js';
import { restoreLabels } from './set-labels.js';

/** A summary of the stored capture, or null; call before the first session is attached. */
export function findStored() {
  const found = store.peek();
  state.restorePending = !!found;
  return found;
}

/** The stored document's text: in localStorage, or in IndexedDB behind its marker. */
async function storedText() {
  const text = localStorage.getItem(store.key);
  if (!isMarker(text)) return text;
  const big = await idbGet();
  if (typeof big !== 'string') throw new Error('the saved capture is missing from IndexedDB');
  return big;
}

async function loadStored() {
  // Null only if the store was emptied since the offer: fromJSON refuses it (SCHEMA_ERROR), as a damaged one.
  const session = CaptureSession.fromJSON(state.magcal, /** @type {string} */ (await storedText()));
  restoreLabels(session);
  return session;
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
      useSession(await loadStored());
      done('restored');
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
    const text = await storedText().catch(() => null);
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
