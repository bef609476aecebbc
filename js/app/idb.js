// The stored session in IndexedDB, for a session larger than localStorage
// holds (about 140,000 samples). Written from the session worker (off the
// main thread), read by the page (the restore).
//
// The binary form (since 8 x 400,000 samples): the key IDB_KEY holds the
// session's document without its samples (schema BINARY_SCHEMA: options,
// azimuths with count and selection, calibration, ...), and each azimuth's
// samples are chunks of CHUNK samples under ['chunk', azimuthDeg, k]:
// {x, y, t} Float64Arrays of samples k*CHUNK to (k+1)*CHUNK, bit for bit.
// One transaction writes the changed chunks and the document together, so
// a stored session is always whole. The previous form, the magcal.session
// text under IDB_KEY, is still read (restore.js).
const DB = 'magcal';
const STORE = 'sessions';
export const IDB_KEY = 'magcal.session';
export const BINARY_SCHEMA = 'magcal.session.binary';
/** Samples per stored chunk: 3 x 128 KiB; a save rewrites only the chunks samples were appended to. */
export const CHUNK = 16384;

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
 * @param {(store: IDBObjectStore) => IDBRequest | void} fn
 * @returns {Promise<any>}
 */
function run(mode, fn) {
  return open().then((db) => new Promise((resolve, reject) => {
    const tx = db.transaction(STORE, mode);
    const req = fn(tx.objectStore(STORE));
    tx.oncomplete = () => { db.close(); resolve(req ? req.result : undefined); };
    tx.onerror = tx.onabort = () => { db.close(); reject(tx.error ?? new Error('IndexedDB transaction failed')); };
  }));
}

/** The keys of an azimuth's chunks. @param {number} az */
const chunksOf = (az) => IDBKeyRange.bound(['chunk', az], ['chunk', az, []]);

/** Stores a document's text (the previous form; tests write it to check the migration). */
/** @param {string} text */
export const idbPut = (text) => run('readwrite', (s) => s.put(text, IDB_KEY));
/** The stored document (the binary form's, or the previous form's text), or undefined. */
export const idbGet = () => run('readonly', (s) => s.get(IDB_KEY));
/** Deletes the stored session (document and chunks). */
export const idbDelete = () => run('readwrite', (s) => s.clear());

/**
 * Writes a session in the binary form, in one transaction: `clearAll`
 * first empties the store (no earlier form or session is left); the chunks
 * of the azimuths in `rewrite` and `drop` are deleted, `writes` put, then
 * the document.
 * @param {{doc: object, writes: {az: number, k: number, x: Float64Array, y: Float64Array, t: Float64Array}[], rewrite: number[], drop: number[], clearAll: boolean}} w
 */
export const idbPutBinary = (w) => run('readwrite', (s) => {
  if (w.clearAll) s.clear();
  for (const az of [...w.rewrite, ...w.drop]) s.delete(chunksOf(az));
  for (const c of w.writes) s.put({ x: c.x, y: c.y, t: c.t }, ['chunk', c.az, c.k]);
  s.put(w.doc, IDB_KEY);
});

/**
 * Reads the binary form's samples back into the document (x, y, t
 * Float64Arrays per azimuth), a chunk per task (a cursor step), so that
 * 3.2 M samples are no long task. Throws when a chunk is missing or short.
 * @param {import('./session-internals').BinarySessionDocument} doc the document idbGet() gave
 * @returns {Promise<import('./session-internals').ColumnSessionDocument>} the document with its columns
 */
export function idbReadColumns(doc) {
  const azimuths = doc.azimuths.map((/** @type {any} */ a) => ({ ...a, x: new Float64Array(a.count), y: new Float64Array(a.count), t: new Float64Array(a.count), filled: 0 }));
  const byAz = new Map(azimuths.map((/** @type {any} */ a) => [a.azimuthDeg, a]));
  return open().then((db) => new Promise((resolve, reject) => {
    const tx = db.transaction(STORE, 'readonly');
    const req = tx.objectStore(STORE).openCursor(IDBKeyRange.bound(['chunk'], ['chunk', []]));
    let bad = '';
    req.onsuccess = () => {
      const cur = req.result;
      if (!cur) return;
      const [, az, k] = /** @type {any[]} */ (cur.key);
      const a = byAz.get(az);
      const v = cur.value;
      const start = k * CHUNK;
      const n = a ? Math.min(CHUNK, a.count - start) : 0;
      if (!a || n <= 0) {
        cur.continue();
        return;
      }
      if (!(v?.x instanceof Float64Array) || v.x.length !== n || v.y?.length !== n || v.t?.length !== n) {
        bad = `chunk ${k} of ${az}° holds ${v?.x?.length ?? 'no'} samples, expected ${n}`;
        tx.abort();
        return;
      }
      a.x.set(v.x, start);
      a.y.set(v.y, start);
      a.t.set(v.t, start);
      a.filled += n;
      cur.continue();
    };
    tx.oncomplete = () => {
      db.close();
      const short = azimuths.find((/** @type {any} */ a) => a.filled !== a.count);
      if (short) reject(new Error(`the saved capture is incomplete in IndexedDB: ${short.filled} of ${short.count} samples at ${short.azimuthDeg}°`));
      else resolve({ ...doc, schema: 'magcal.session', version: 1, azimuths: azimuths.map((/** @type {any} */ a) => ({ azimuthDeg: a.azimuthDeg, count: a.count, selection: a.selection, x: a.x, y: a.y, t: a.t })) });
    };
    tx.onerror = tx.onabort = () => {
      db.close();
      reject(new Error(bad ? `the saved capture is damaged in IndexedDB: ${bad}` : String(tx.error?.message ?? 'IndexedDB read failed')));
    };
  }));
}

/**
 * What localStorage holds for a session kept in IndexedDB: the summary the
 * restore offer shows (the same fields as the document's), and where the
 * document is.
 */
/**
 * @param {{savedAt: string, totalSamples: number, azimuths: {azimuthDeg: number, count: number}[]}} doc
 * @param {number} chars the stored size (bytes of samples in the binary form)
 */
export const markerOf = (doc, chars) => JSON.stringify({ schema: 'magcal.session.marker', in: 'indexeddb', format: 'binary', savedAt: doc.savedAt, totalSamples: doc.totalSamples, azimuths: doc.azimuths.map((a) => ({ azimuthDeg: a.azimuthDeg, count: a.count })), chars });
/** @param {unknown} text */
export const isMarker = (text) => typeof text === 'string' && text.startsWith('{"schema":"magcal.session.marker"');
