/**
 * Keeps a capture session in browser storage (localStorage or anything with
 * its getItem/setItem/removeItem) so a reload or a crash loses nothing.
 * A save that does not fit is reported, never thrown, and never touches
 * the in-memory session.
 * @module magcal/capture/storage
 */
import { CaptureSession } from './session.js';

/**
 * @typedef {{ok: true, chars: number, samples: number, savedAt: string}
 *   | {ok: false, reason: 'too-large' | 'quota' | 'unavailable', chars: number, samples: number, message: string}} SaveResult
 */

/**
 * @param {{storage?: Storage | null, key?: string, maxChars?: number}} [options]
 *   maxChars: refuse larger documents up front (browsers allow about 5 M
 *   characters per origin in localStorage).
 */
export function createSessionStore(options = {}) {
  const key = options.key ?? 'magcal.session';
  const maxChars = options.maxChars ?? 4_500_000;
  const storage = options.storage !== undefined ? options.storage : globalThis.localStorage ?? null;

  return {
    key,
    maxChars,
    /**
     * Serialises and stores the session.
     * @param {CaptureSession} session
     * @returns {SaveResult}
     */
    save(session) {
      const samples = session.totalSamples;
      if (!storage) return { ok: false, reason: 'unavailable', chars: 0, samples, message: 'no browser storage here: export the session to keep it' };
      const text = JSON.stringify(session);
      if (text.length > maxChars)
        return { ok: false, reason: 'too-large', chars: text.length, samples,
          message: `the session (${text.length} characters, ${samples} samples) is larger than the ${maxChars}-character storage budget: it is NOT saved, export it` };
      try {
        storage.setItem(key, text);
      } catch (e) {
        return { ok: false, reason: 'quota', chars: text.length, samples,
          message: `browser storage is full (${/** @type {Error} */ (e).name || 'error'}): the session (${samples} samples) is NOT saved, export it; the capture goes on in memory` };
      }
      return { ok: true, chars: text.length, samples, savedAt: new Date().toISOString() };
    },
    /**
     * A stored session's summary without restoring it, or null.
     * @returns {{savedAt: string, totalSamples: number, azimuths: number, withSamples: number[], chars: number} | null}
     */
    peek() {
      const text = storage?.getItem(key);
      if (!text) return null;
      try {
        const d = JSON.parse(text);
        // withSamples: the azimuths that hold samples (a list of 8 may have 2 captured).
        const filled = d.azimuths.filter((/** @type {any} */ a) => Number(a.count) > 0).map((/** @type {any} */ a) => Number(a.azimuthDeg));
        return { savedAt: String(d.savedAt), totalSamples: Number(d.totalSamples), azimuths: d.azimuths.length, withSamples: filled, chars: text.length };
      } catch {
        return null;
      }
    },
    /**
     * Restores the stored session (null when there is none); throws
     * SCHEMA_ERROR when it is damaged.
     * @param {import('../../index.d.ts').Magcal} magcal
     */
    load(magcal) {
      const text = storage?.getItem(key);
      return text ? CaptureSession.fromJSON(magcal, text) : null;
    },
    clear() {
      storage?.removeItem(key);
    },
  };
}

/**
 * Saves the session after each change, at most once per `delayMs` (a 1 kHz
 * stream would otherwise re-serialise it a thousand times a second).
 * `onResult` gets every SaveResult, so a page can tell the user at once
 * when storage is full.
 * @param {CaptureSession} session
 * @param {ReturnType<typeof createSessionStore>} store
 * @param {{delayMs?: number, onResult?: (r: SaveResult) => void}} [options]
 */
export function autoSave(session, store, options = {}) {
  const delay = options.delayMs ?? 300;
  /** @type {ReturnType<typeof setTimeout> | null} */
  let timer = null;
  const flush = () => {
    if (timer !== null) clearTimeout(timer);
    timer = null;
    const r = store.save(session);
    options.onResult?.(r);
    return r;
  };
  const onChange = () => {
    if (timer === null) timer = setTimeout(flush, delay);
  };
  session.addEventListener('change', onChange);
  return {
    /** Saves now if a save is pending (e.g. on pagehide). */
    flush,
    get pending() {
      return timer !== null;
    },
    stop() {
      session.removeEventListener('change', onChange);
      if (timer !== null) clearTimeout(timer);
      timer = null;
    },
  };
}
