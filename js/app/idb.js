// The stored session's text in IndexedDB, for a session larger than
// localStorage holds (about 140,000 samples). Used from the session worker
// (the write, off the main thread) and from the page (the restore).
const DB = 'magcal';
const STORE = 'sessions';
export const IDB_KEY = 'magcal.session';

function open() {
  return new Promise((resolve, reject) => {
    const r = indexedDB.open(DB, 1);
    r.onupgradeneeded = () => r.result.createObjectStore(STORE);
    r.onsuccess = () => resolve(r.result);
    r.onerror = () => reject(r.error ?? new Error('IndexedDB could not be opened'));
  });
}

/**
 * @param {IDBTransactionMode} mode
 * @param {(store: IDBObjectStore) => IDBRequest} fn
 * @returns {Promise<any>}
 */
function run(mode, fn) {
  return open().then((db) => new Promise((resolve, reject) => {
    const tx = db.transaction(STORE, mode);
    const req = fn(tx.objectStore(STORE));
    tx.oncomplete = () => { db.close(); resolve(req.result); };
    tx.onerror = tx.onabort = () => { db.close(); reject(tx.error ?? new Error('IndexedDB transaction failed')); };
  }));
}

/** Stores the session document's text. */
/** @param {string} text */
export const idbPut = (text) => run('readwrite', (s) => s.put(text, IDB_KEY));
/** The stored text, or undefined. */
export const idbGet = () => run('readonly', (s) => s.get(IDB_KEY));
export const idbDelete = () => run('readwrite', (s) => s.delete(IDB_KEY));

/**
 * What localStorage holds for a session kept in IndexedDB: the summary the
 * restore offer shows (the same fields as the document's), and where the
 * document is.
 */
/**
 * @param {{savedAt: string, totalSamples: number, azimuths: {azimuthDeg: number, count: number}[]}} doc
 * @param {number} chars
 */
export const markerOf = (doc, chars) => JSON.stringify({ schema: 'magcal.session.marker', in: 'indexeddb', savedAt: doc.savedAt, totalSamples: doc.totalSamples, azimuths: doc.azimuths.map((a) => ({ azimuthDeg: a.azimuthDeg, count: a.count })), chars });
/** @param {unknown} text */
export const isMarker = (text) => typeof text === 'string' && text.startsWith('{"schema":"magcal.session.marker"');
