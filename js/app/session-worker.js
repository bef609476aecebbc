// Module worker: writes a capture session's magcal.session document off
// the main thread (JSON of 100,000 samples was a task of about 1 s). Request
// {id, meta, sets: [{azimuthDeg, selection, x, y, t}], blob} (the columns
// are transferred copies); reply {id, text}, {id, blob} or {id, error}. The document is the
// package's own (sessionToJSON), so it is the text JSON.stringify(session)
// gives on the page.
// Request {id, binary: {doc, writes, rewrite, drop, clearAll}}: writes the
// session's binary form to IndexedDB (idb.js: the chunks of samples that
// changed and the document, one transaction); reply {id, idb: {marker, chars}}.
// Request {id, coverage: {x, y, fit}}: magcal.coverage() and turnStarts() of
// the points around the fit, in this worker's own wasm (the same functions:
// the same result; 400,000 samples cost 50-75 ms, a task the page's restore
// leaves here); reply {id, cov: {c, starts}}.
// Request {id, readColumns: doc}: the binary form's samples read from
// IndexedDB here (on the page, deserialising 77 MB of chunks set off
// garbage collections of about 50 ms each); reply {id, columns: doc with its
// Float64Arrays, transferred}.
import { createMagcal } from '../src/index.web.js';
import { sessionToJSON } from '../src/capture/serialise.js';
import { idbPutBinary, idbReadColumns, markerOf } from './idb.js';

/** @type {Promise<any> | null} */
let magcal = null;

/**
 * One request: the session's parts but its columns (meta), and the columns.
 * @typedef {Omit<import('../src/capture/serialise.js').SerialisableSession, 'sets'>} SessionMeta
 * @typedef {{ azimuthDeg: number, selection: import('../capture.d.ts').TurnSelection, x: Float64Array, y: Float64Array, t: Float64Array }} SessionColumns
 * @typedef {{ id: number, meta: SessionMeta, sets: SessionColumns[], blob?: boolean, idb?: boolean,
 *   readColumns?: import('./session-internals').BinarySessionDocument,
 *   coverage?: { x: Float64Array, y: Float64Array, fit: import('../index.d.ts').EllipseFit },
 *   binary?: Parameters<typeof idbPutBinary>[0] & { doc: import('./session-internals').BinarySessionDocument } }} SessionRequest
 */

self.onmessage = async (/** @type {MessageEvent<SessionRequest>} */ e) => {
  const { id, meta, sets } = e.data;
  try {
    if (e.data.readColumns) {
      const full = await idbReadColumns(e.data.readColumns);
      self.postMessage({ id, columns: full }, { transfer: full.azimuths.flatMap((a) => [a.x.buffer, a.y.buffer, a.t.buffer]) });
      return;
    }
    if (e.data.coverage) {
      const { x, y, fit } = e.data.coverage;
      const api = await (magcal ??= createMagcal({ simulator: 'onDemand' }));
      const pts = { x, y };
      self.postMessage({ id, cov: { c: api.coverage(pts, fit), starts: api.turnStarts(pts, fit) } });
      return;
    }
    if (e.data.binary) {
      const w = e.data.binary;
      await idbPutBinary(w);
      self.postMessage({ id, idb: { marker: markerOf(w.doc, w.doc.bytes), chars: w.doc.bytes } });
      return;
    }
    const view = (/** @type {Float64Array} */ a) => ({ view: () => a });
    const session = {
      ...meta,
      sets: new Map(sets.map((s) => [s.azimuthDeg, { count: s.x.length, selection: s.selection, x: view(s.x), y: view(s.y), t: view(s.t) }])),
    };
    const doc = sessionToJSON(session);
    const text = JSON.stringify(doc);
    // A file to download comes back as a Blob (passed by reference): the
    // text of 800,000 samples (25 M characters) copied to the page and
    // encoded there was a task of about 1.8 s.
    if (e.data.blob) self.postMessage({ id, blob: new Blob([text], { type: 'application/json' }) });
    else self.postMessage({ id, text });
  } catch (err) {
    self.postMessage({ id, error: String(/** @type {{ message?: unknown } | null | undefined} */ (err)?.message ?? err) });
  }
};
