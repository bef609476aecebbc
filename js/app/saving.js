// The session kept in this browser (localStorage) so a reload loses
// nothing: saved 300 ms after each change, never during the restore offer
// or while an import adds samples, and flushed on pagehide.
import { createSessionStore, autoSave } from '../src/capture/index.js';
import { state } from './page.js';
import { plural } from './text.js';
import { saved } from './status.js';

export const store = createSessionStore();
let saver = null;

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

/** Saves the page's session after each change from now on. */
export function startSaver() {
  saver?.stop();
  saver = autoSave(state.session, sizedStore, { delayMs: 300, onResult: saved });
}

/** No more saves until startSaver() (a new session, the restore offer, an import adding samples). */
export function stopSaver() {
  saver?.stop();
  saver = null;
}

/** Saves now (a pending change, or `force`: at once even for a large session). */
export function saveNow({ force = false } = {}) {
  if (!saver) return;
  if (force) nextSaveAt = 0;
  saver.flush();
}

/** A reload or a closed tab: save what the debounce has not written yet. */
export function saveOnPagehide() {
  addEventListener('pagehide', () => {
    if (!saver || !(saver.pending || deferredSave)) return;
    nextSaveAt = 0;
    saver.flush();
  });
}
