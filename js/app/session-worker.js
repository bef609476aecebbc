// Module worker: writes a capture session's magcal.session document off
// the main thread (JSON of 100,000 samples was a task of about 1 s). Request
// {id, meta, sets: [{azimuthDeg, selection, x, y, t}]} (the columns are
// transferred copies); reply {id, text} or {id, error}. The document is the
// package's own (sessionToJSON), so it is the text JSON.stringify(session)
// gives on the page.
import { sessionToJSON } from '../src/capture/serialise.js';

self.onmessage = (e) => {
  const { id, meta, sets } = e.data;
  try {
    const view = (a) => ({ view: () => a });
    const session = {
      ...meta,
      sets: new Map(sets.map((s) => [s.azimuthDeg, { count: s.x.length, selection: s.selection, x: view(s.x), y: view(s.y), t: view(s.t) }])),
    };
    self.postMessage({ id, text: JSON.stringify(sessionToJSON(session)) });
  } catch (err) {
    self.postMessage({ id, error: String(err?.message ?? err) });
  }
};
