// Module worker: writes a capture session's magcal.session document off
// the main thread (JSON of 100,000 samples was a task of about 1 s). Request
// {id, meta, sets: [{azimuthDeg, selection, x, y, t}], blob} (the columns
// are transferred copies); reply {id, text}, {id, blob} or {id, error}. The document is the
// package's own (sessionToJSON), so it is the text JSON.stringify(session)
// gives on the page.
import { sessionToJSON } from '../src/capture/serialise.js';
import { idbPut, markerOf } from './idb.js';

/**
 * One request: the session's parts but its columns (meta), and the columns.
 * @typedef {Omit<import('../src/capture/serialise.js').SerialisableSession, 'sets'>} SessionMeta
 * @typedef {{ azimuthDeg: number, selection: import('../capture.d.ts').TurnSelection, x: Float64Array, y: Float64Array, t: Float64Array }} SessionColumns
 * @typedef {{ id: number, meta: SessionMeta, sets: SessionColumns[], blob?: boolean, idb?: boolean }} SessionRequest
 */

self.onmessage = async (/** @type {MessageEvent<SessionRequest>} */ e) => {
  const { id, meta, sets } = e.data;
  try {
    const view = (/** @type {Float64Array} */ a) => ({ view: () => a });
    const session = {
      ...meta,
      sets: new Map(sets.map((s) => [s.azimuthDeg, { count: s.x.length, selection: s.selection, x: view(s.x), y: view(s.y), t: view(s.t) }])),
    };
    const doc = sessionToJSON(session);
    const text = JSON.stringify(doc);
    // Larger than localStorage holds: the document goes to IndexedDB from
    // here, the page keeps only a summary (the marker) in localStorage.
    if (e.data.idb) {
      await idbPut(text);
      self.postMessage({ id, idb: { marker: markerOf(doc, text.length), chars: text.length } });
      return;
    }
    // A file to download comes back as a Blob (passed by reference): the
    // text of 800,000 samples (25 M characters) copied to the page and
    // encoded there was a task of about 1.8 s.
    if (e.data.blob) self.postMessage({ id, blob: new Blob([text], { type: 'application/json' }) });
    else self.postMessage({ id, text });
  } catch (err) {
    self.postMessage({ id, error: String(/** @type {{ message?: unknown } | null | undefined} */ (err)?.message ?? err) });
  }
};
