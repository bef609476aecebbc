// Sets known only by a name (a label in the azimuth column, or the core's
// "turn N" from splitting an unlabelled log) have no heading. The core
// calibrates them as such (azimuth unknown, the name in the report), as
// `magcal calibrate` does with the same file; the page holds each on a slot
// of its azimuth list (placement.js) and this map says which slot holds
// which name. It is kept per session, and for the stored session in
// localStorage under its createdAt, so that a restore calibrates the same.
const KEY = 'magcal.setLabels';
/** @typedef {{createdAt: string}} Session the capture session (only its identity and createdAt are read) */
/** @type {WeakMap<Session, Map<number, string>>} */
const bySession = new WeakMap();

/** The stored session's slot names, written beside it. @param {Session} session */
function persist(session) {
  try {
    const slots = [...(bySession.get(session) ?? new Map())];
    if (slots.length) localStorage.setItem(KEY, JSON.stringify({ createdAt: session.createdAt, slots }));
  } catch { /* private mode: the names last as long as the tab */ }
}

/**
 * Records that the slots `azimuths[k]` of `session` hold the sets named `names[k]`.
 * @param {Session} session @param {string[]} names @param {number[]} azimuths
 */
export function holdLabels(session, names, azimuths) {
  const map = bySession.get(session) ?? new Map();
  names.forEach((name, k) => map.set(azimuths[k], String(name)));
  bySession.set(session, map);
  persist(session);
}

/** The name of the set held at azimuth slot `az`, or null (a set with a known heading). @param {Session} session @param {number} az */
export const labelOf = (session, az) => bySession.get(session)?.get(az) ?? null;

/** After a restore: the names stored with that session, if they are its own. @param {Session} session */
export function restoreLabels(session) {
  try {
    const saved = JSON.parse(localStorage.getItem(KEY) ?? 'null');
    if (saved?.createdAt === session.createdAt && Array.isArray(saved.slots)) bySession.set(session, new Map(saved.slots));
  } catch { /* nothing stored */ }
}
