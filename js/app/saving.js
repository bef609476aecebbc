// The session kept in this browser (localStorage, or IndexedDB for one
// larger than localStorage holds, with a summary in localStorage) so a reload loses
// nothing: saved 300 ms after each change, never during the restore offer
// or while an import adds samples, and flushed on pagehide. A session of
// 5,000 samples or more is serialised in a worker (session-worker.js): on
// the main thread it cost about 10 ms per 1,000 samples, a task of about
// 1 s for 100,000; only the localStorage write itself stays here.
import { createSessionStore } from '../src/capture/index.js';
import { state, yieldToPage } from './page.js';
import { plural } from './text.js';
import { saved } from './status.js';
import { isWriter } from './writer-lock.js';
import { idbDelete } from './idb.js';

export const store = createSessionStore();
/** From this many samples the document is written in the worker. */
const WORKER_FROM = 5000;
/**
 * The saver of one session: its change listener, the timer of the save due, the save in flight.
 * @typedef {{ session: AppSession, timer: number | null, inFlight: Promise<void> | null, again: boolean, seq: number, onChange: () => void }} Saver
 * @typedef {import('./session-internals').AppSession} AppSession
 * @typedef {import('../capture.d.ts').SaveResult} SaveResult
 * @typedef {{ marker: string, chars: number }} IdbWritten what the worker wrote to IndexedDB (the marker for localStorage)
 */
/** @type {Saver | null} */
let saver = null;

/**
 * localStorage holds about 5 M characters; a session's document is about
 * 32 characters a sample. Larger sessions are refused from the count alone,
 * without serialising megabytes every 300 ms.
 */
/** @param {AppSession} s @returns {SaveResult | null} */
function tooLarge(s) {
  const estimate = 32 * s.totalSamples + 4096;
  if (estimate <= store.maxChars * 1.05) return null;
  return { ok: false, reason: 'too-large', chars: estimate, samples: s.totalSamples,
    message: `the session (${plural(s.totalSamples, 'sample')}, about ${(estimate / 1e6).toFixed(1)} M characters) is larger than this browser's ${(store.maxChars / 1e6).toFixed(1)} M-character storage: it is NOT saved here, export it (Export session)` };
}

// ---- The document in a worker -----------------------------------------------

/** @type {Worker | null} */
let worker = null;
let nextId = 1;
/** @type {Map<number, { resolve: (v: string | Blob | IdbWritten) => void, reject: (e: Error) => void }>} */
const waiting = new Map();

function sessionWorker() {
  if (worker) return worker;
  worker = new Worker(new URL('./session-worker.js', import.meta.url), { type: 'module' });
  worker.onmessage = (e) => {
    const w = waiting.get(e.data.id);
    waiting.delete(e.data.id);
    if (e.data.error) w?.reject(new Error(e.data.error));
    else w?.resolve(e.data.blob ?? e.data.idb ?? e.data.text);
  };
  worker.onerror = (e) => {
    for (const w of waiting.values()) w.reject(new Error(`session worker failed: ${e.message ?? e}`));
    waiting.clear();
    worker = null;
  };
  return worker;
}

/**
 * The session's magcal.session text (what JSON.stringify(session) gives):
 * written in the worker for a large session, here for a small one. With
 * `blob`, a Blob of it (for a download).
 * @param {AppSession} s @param {{ blob?: boolean, idb?: boolean }} [options]
 * @returns {Promise<string | Blob | IdbWritten>} with `idb`, what the worker wrote to IndexedDB
 */
export async function sessionText(s, { blob = false, idb = false } = {}) {
  const here = () => (blob ? new Blob([JSON.stringify(s)], { type: 'application/json' }) : JSON.stringify(s));
  if (s.totalSamples < WORKER_FROM) return here();
  let w;
  try {
    w = sessionWorker();
  } catch {
    return here();
  }
  // Copies of the columns, transferred: a few ms for 100,000 samples; for a
  // larger session one azimuth per task (all 800,000 at once took 50 ms).
  /** @type {import('./session-worker.js').SessionColumns[]} */
  const sets = [];
  for (const a of [...s.azimuthsDeg]) {
    const set = s.sets.get(a);
    if (!set) continue;
    sets.push({ azimuthDeg: a, selection: set.selection, x: set.x.view().slice(), y: set.y.view().slice(), t: set.t.view().slice() });
    if (s.totalSamples > 200_000) await yieldToPage();
  }
  // The rest as it is once the columns are copied (the count from the copies).
  const meta = {
    createdAt: s.createdAt, options: s.options, azimuthsDeg: sets.map((c) => c.azimuthDeg), currentAzimuthDeg: s.currentAzimuthDeg,
    sourceFormat: s.sourceFormat, totalSamples: sets.reduce((n, c) => n + c.x.length, 0), calibration: s.calibration, calibrationCurrent: s.calibrationCurrent,
  };
  const id = nextId++;
  return new Promise((resolve, reject) => {
    waiting.set(id, { resolve, reject });
    w.postMessage({ id, meta, sets, blob, idb }, sets.flatMap((c) => [c.x.buffer, c.y.buffer, c.t.buffer]));
  });
}

/** Stores a document's text as the store does (same outcomes and messages). */
/** @param {AppSession} s @param {string} text @returns {SaveResult} */
function storeText(s, text) {
  const samples = s.totalSamples;
  if (text.length > store.maxChars)
    return { ok: false, reason: 'too-large', chars: text.length, samples,
      message: `the session (${text.length} characters, ${samples} samples) is larger than the ${store.maxChars}-character storage budget: it is NOT saved, export it` };
  try {
    // The one part left on the main thread (workers have no localStorage):
    // 90-220 ms for the 3.2 M characters of 100,000 samples.
    performance.mark('save:write');
    localStorage.setItem(store.key, text);
    performance.measure('save:write', 'save:write');
  } catch (e) {
    return { ok: false, reason: 'quota', chars: text.length, samples,
      message: `browser storage is full (${/** @type {Error} */ (e).name || 'error'}): the session (${samples} samples) is NOT saved, export it; the capture goes on in memory` };
  }
  return { ok: true, chars: text.length, samples, savedAt: new Date().toISOString() };
}

/** The summary of a session kept in IndexedDB, in localStorage where the restore offer looks. */
/** @param {AppSession} s @param {IdbWritten} r @returns {SaveResult & { where?: string }} */
function storeMarker(s, r) {
  try {
    localStorage.setItem(store.key, r.marker);
  } catch (e) {
    return { ok: false, reason: 'quota', chars: r.chars, samples: s.totalSamples,
      message: `browser storage is full (${/** @type {Error} */ (e).name || 'error'}): the session (${s.totalSamples} samples) is NOT saved, export it` };
  }
  return { ok: true, chars: r.chars, samples: s.totalSamples, savedAt: new Date().toISOString(), where: 'IndexedDB' };
}

/**
 * Once a session is saved in localStorage, an earlier copy in IndexedDB
 * (behind the marker it replaced) is deleted: nothing is kept that no
 * summary points to. Passes the save's outcome through.
 */
let idbMayHold = typeof indexedDB !== 'undefined';
const heldInIdb = (/** @type {SaveResult} */ outcome) => ((idbMayHold = true), outcome);
/** @param {SaveResult} outcome */
function dropIdbCopy(outcome) {
  if (outcome.ok && idbMayHold) {
    idbMayHold = false;
    idbDelete().catch((e) => console.warn(`magcal: the earlier IndexedDB copy could not be deleted (${e.message})`));
  }
  return outcome;
}

/** Deletes the stored session: the summary or document in localStorage and the document in IndexedDB. */
export async function discardStored() {
  store.clear();
  if (typeof indexedDB === 'undefined') return;
  await idbDelete();
  idbMayHold = false;
}

// ---- Saving after changes -----------------------------------------------------

/** One save of `s` now: here for a small session (or `sync`), else in the worker, one at a time. */
/** @param {Saver} sv @param {{ sync?: boolean }} [options] */
function save(sv, { sync = false } = {}) {
  const s = sv.session;
  const big = tooLarge(s);
  // Larger than localStorage: IndexedDB, written by the worker (idb.js).
  const useIdb = !!big && typeof indexedDB !== 'undefined';
  // On pagehide an IndexedDB write would not finish: the last one stands.
  if (useIdb && sync) return;
  // Each save has a number: a document from the worker is written only if
  // no later save (one on pagehide, here and now) was made meanwhile.
  if ((big && !useIdb) || sync || s.totalSamples < WORKER_FROM) {
    sv.seq++;
    return saved(dropIdbCopy(big && !useIdb ? big : store.save(s)));
  }
  if (sv.inFlight) {
    sv.again = true;
    return;
  }
  const seq = ++sv.seq;
  sv.inFlight = sessionText(s, { idb: useIdb }).then((text) => {
    // Not written once the page has moved on (another session, the restore offer, a later save).
    if (saver === sv && !state.restorePending && sv.seq === seq) saved(typeof text === 'string' ? dropIdbCopy(storeText(s, text)) : heldInIdb(storeMarker(s, /** @type {IdbWritten} */ (text))));
  }, (e) => {
    if (saver === sv) saved(useIdb ? { ok: false, reason: 'quota', chars: 0, samples: s.totalSamples, message: `the session (${s.totalSamples} samples) could not be saved in IndexedDB (${e.message}): it is NOT saved, export it` } : store.save(s));
    console.warn(`magcal: the session worker failed (${e.message}); saved on the page`);
  }).finally(() => {
    sv.inFlight = null;
    if (sv.again && saver === sv) {
      sv.again = false;
      save(sv);
    }
  });
}

/** Saves the page's session 300 ms after each change from now on. */
export function startSaver() {
  stopSaver();
  // A tab that does not hold the writer lock never saves (writer-lock.js).
  if (!isWriter()) return;
  const sv = /** @type {Saver} */ ({ session: state.session, timer: null, inFlight: null, again: false, seq: 0 });
  sv.onChange = () => {
    if (sv.timer === null) sv.timer = setTimeout(() => { sv.timer = null; save(sv); }, 300);
  };
  sv.session.addEventListener('change', sv.onChange);
  saver = sv;
}

/** No more saves until startSaver() (a new session, the restore offer, an import adding samples). */
export function stopSaver() {
  if (!saver) return;
  saver.session.removeEventListener('change', saver.onChange);
  clearTimeout(saver.timer ?? undefined);
  saver = null;
}

/** Saves now (a new session at once, an import's samples in one save at its end). */
export function saveNow() {
  if (!saver) return;
  clearTimeout(saver.timer ?? undefined);
  saver.timer = null;
  save(saver);
}

/** Whether a save is due: a change not yet written, or a save in flight or queued. */
/** @type {(sv: Saver | null) => sv is Saver} */
const pending = (sv) => !!sv && (sv.timer !== null || !!sv.inFlight || sv.again);

/**
 * A hidden tab (switched away, minimised, about to close): what is not
 * written yet is saved at once, without the 300 ms wait; the worker's
 * IndexedDB write finishes while the hidden tab lives. A reload or a closed
 * tab (pagehide): saved here and now; an IndexedDB write started then does
 * not finish in Chromium (measured: a put issued in pagehide is not there
 * after the close), so a large session keeps its last write.
 */
export function saveOnPagehide() {
  addEventListener('visibilitychange', () => {
    if (document.visibilityState === 'hidden' && saver && saver.timer !== null) saveNow();
  });
  addEventListener('pagehide', () => {
    if (!pending(saver)) return;
    clearTimeout(saver.timer ?? undefined);
    saver.timer = null;
    save(saver, { sync: true });
  });
}
