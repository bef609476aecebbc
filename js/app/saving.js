// The session kept in this browser (localStorage, or IndexedDB for one
// larger than localStorage holds, with a summary in localStorage) so a reload loses
// nothing: saved 300 ms after each change, never during the restore offer
// or while an import adds samples, and flushed on pagehide. A session of
// 5,000 samples or more is serialised in a worker (session-worker.js): on
// the main thread it cost about 10 ms per 1,000 samples, a task of about
// 1 s for 100,000; only the localStorage write itself stays here.
// In IndexedDB the session is binary (idb.js: chunks of Float64Arrays),
// written by the worker; a save copies and writes only the chunks samples
// were appended to since the last write (a whole azimuth again after a
// Redo or a discard), so during a capture each save is small and a closed
// tab loses at most the last 300 ms and the write in flight.
import { createSessionStore } from '../src/capture/index.js';
import { sessionToJSON } from '../src/capture/serialise.js';
import { state, yieldToPage } from './page.js';
import { plural, messageOf } from './text.js';
import { saved } from './status.js';
import { isWriter } from './writer-lock.js';
import { idbDelete, idbReadColumns, BINARY_SCHEMA, CHUNK } from './idb.js';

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
/**
 * The requests in flight, by id: each resolves to what its kind of reply carries.
 * @typedef {string | Blob | IdbWritten | import('./session-internals').ColumnSessionDocument | { c: unknown, starts: unknown }} WorkerReply
 * @type {Map<number, { resolve: (v: any) => void, reject: (e: Error) => void }>}
 */
const waiting = new Map();

function sessionWorker() {
  if (worker) return worker;
  worker = new Worker(new URL('./session-worker.js', import.meta.url), { type: 'module' });
  worker.onmessage = (e) => {
    const w = waiting.get(e.data.id);
    waiting.delete(e.data.id);
    if (e.data.error) w?.reject(new Error(e.data.error));
    else w?.resolve(e.data.blob ?? e.data.idb ?? e.data.cov ?? e.data.columns ?? e.data.text);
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
export async function sessionText(s, { blob = false } = {}) {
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
    w.postMessage({ id, meta, sets, blob }, sets.flatMap((c) => [c.x.buffer, c.y.buffer, c.t.buffer]));
  });
}


// ---- The binary form in IndexedDB -----------------------------------------------

/**
 * What IndexedDB holds, per azimuth: the set object, its epoch and the
 * samples written (a prefix of the set's while set and epoch match), or
 * null when unknown (the next write replaces everything).
 * @type {Map<number, {set: import('./session-internals').SessionSet, epoch: number, count: number}> | null}
 */
let idbHeld = null;

/** A restored session is what IndexedDB holds: its next save writes only what changes. @param {AppSession} s */
export function noteStored(s) {
  idbHeld = new Map([...s.sets].map(([az, set]) => [az, { set, epoch: set.epoch, count: set.count }]));
}

/**
 * The session's document without samples (the binary form's, idb.js):
 * `counts` the samples copied per azimuth.
 * @param {AppSession} s @param {Map<number, number> & {sel: Map<number, import('../capture.d.ts').TurnSelection>}} counts
 * @returns {import('./session-internals').BinarySessionDocument}
 */
function binaryDoc(s, counts) {
  const none = new Float64Array(0);
  const view = () => none;
  const azimuthsDeg = [...counts.keys()];
  const sets = new Map(azimuthsDeg.map((a) => [a, { count: counts.get(a) ?? 0, selection: counts.sel.get(a) ?? 'all', x: { view }, y: { view }, t: { view } }]));
  const total = [...counts.values()].reduce((n, c) => n + c, 0);
  const doc = sessionToJSON({ createdAt: s.createdAt, options: s.options, azimuthsDeg, currentAzimuthDeg: s.currentAzimuthDeg, sourceFormat: s.sourceFormat,
    totalSamples: total, sets, calibration: s.calibration, calibrationCurrent: s.calibrationCurrent });
  const azimuths = doc.azimuths.map(({ azimuthDeg, count, selection }) => ({ azimuthDeg, count, selection }));
  return { ...doc, azimuths, schema: BINARY_SCHEMA, version: 2, chunk: CHUNK, bytes: 24 * total };
}

/**
 * Writes the session's binary form in the worker: copies of the chunks
 * that changed since the last write (at most about 131,072 samples (8 chunks) per task,
 * then a yield), transferred. Resolves to {marker, chars}.
 * @param {AppSession} s @returns {Promise<IdbWritten>}
 */
async function binarySave(s) {
  const t0 = performance.now();
  const w = sessionWorker();
  const held = idbHeld;
  /** @type {{az: number, k: number, x: Float64Array, y: Float64Array, t: Float64Array}[]} */
  const writes = [];
  /** @type {number[]} */
  const rewrite = [];
  const counts = /** @type {Map<number, number> & {sel: Map<number, import('../capture.d.ts').TurnSelection>}} */ (
    Object.assign(new Map(), { sel: new Map() }));
  const next = new Map();
  let copied = 0;
  for (const az of [...s.azimuthsDeg]) {
    const set = s.sets.get(az);
    if (!set) continue;
    const n = set.count;
    const prev = held?.get(az);
    const same = prev && prev.set === set && prev.epoch === set.epoch && prev.count <= n;
    if (prev && !same) rewrite.push(az);
    // From the chunk the last write ended in (it is rewritten whole).
    const first = same ? (prev.count === n ? Math.ceil(n / CHUNK) : Math.floor(prev.count / CHUNK)) : 0;
    const x = set.x.view();
    const y = set.y.view();
    const t = set.t.view();
    for (let k = first; k * CHUNK < n; k++) {
      const a = k * CHUNK;
      const b = Math.min(n, a + CHUNK);
      writes.push({ az, k, x: x.slice(a, b), y: y.slice(a, b), t: t.slice(a, b) });
      copied += b - a;
    }
    counts.set(az, n);
    counts.sel.set(az, set.selection);
    next.set(az, { set, epoch: set.epoch, count: n });
    if (copied >= 131_072) {
      copied = 0;
      await yieldToPage();
    }
  }
  const drop = held ? [...held.keys()].filter((a) => !counts.has(a)) : [];
  const doc = binaryDoc(s, counts);
  const written = writes.reduce((m, c) => m + c.x.length, 0);
  const id = nextId++;
  // Unknown until the write commits (a failed or lost write leaves it unknown: the next one writes all).
  idbHeld = null;
  const r = await new Promise((resolve, reject) => {
    waiting.set(id, { resolve, reject });
    w.postMessage({ id, binary: { doc, writes, rewrite, drop, clearAll: !held } }, writes.flatMap((c) => [c.x.buffer, c.y.buffer, c.t.buffer]));
  });
  idbHeld = next;
  // For the tests and the docs' times: samples written, of how many, and how long from the first copy to the commit.
  performance.mark('save:binary-done', { detail: { written, total: doc.totalSamples, ms: performance.now() - t0 } });
  return r;
}

/**
 * Caches an azimuth's coverage computed in the session worker (its own
 * wasm: the same result as on the page), so that a restored session's
 * first render measures no coverage of 400,000 samples here. Resolves to
 * whether it did (false: the page computes it when it needs it).
 * @param {import('./session-internals').SessionSet} set
 */
export async function coverageInWorker(set) {
  if (!set.fit || set.count < 6) return false;
  const n = set.count;
  const fit = set.fit;
  const x = set.x.view().slice();
  const y = set.y.view().slice();
  const id = nextId++;
  try {
    const w = sessionWorker();
    const { c, starts } = await new Promise((resolve, reject) => {
      waiting.set(id, { resolve, reject });
      w.postMessage({ id, coverage: { x, y, fit } }, [x.buffer, y.buffer]);
    });
    if (set.count !== n || set.fit !== fit) return false;
    set.useCoverage(c, starts);
    return true;
  } catch (e) {
    console.warn(`magcal: coverage in the session worker failed (${messageOf(e)}); measured on the page`);
    return false;
  }
}

/**
 * The binary form's document with its samples, read from IndexedDB in the
 * session worker and transferred (idb.js idbReadColumns); on the page when
 * there is no worker.
 * @param {import('./session-internals').BinarySessionDocument} doc
 * @returns {Promise<import('./session-internals').ColumnSessionDocument>}
 */
export async function readColumns(doc) {
  let w;
  try {
    w = sessionWorker();
  } catch {
    return idbReadColumns(doc);
  }
  const id = nextId++;
  return new Promise((resolve, reject) => {
    waiting.set(id, { resolve, reject });
    w.postMessage({ id, readColumns: doc });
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
    idbHeld = null;
    idbDelete().catch((e) => console.warn(`magcal: the earlier IndexedDB copy could not be deleted (${e.message})`));
  }
  return outcome;
}

/** Deletes the stored session: the summary or document in localStorage and the document in IndexedDB. */
export async function discardStored() {
  store.clear();
  if (typeof indexedDB === 'undefined') return;
  idbHeld = null;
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
  sv.inFlight = (useIdb ? binarySave(s) : sessionText(s)).then((text) => {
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
 * after the close), so a large session keeps its last write: made at most
 * 300 ms after a change, and small (only the chunks appended to), so a close
 * loses the last 300 ms and the write in flight at most.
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
