// How the page writes numbers, counts, sizes and user text into HTML.

/**
 * "1 sample", "2 samples", "12,345 samples" (grouping from 10,000). Whole
 * numbers are grouped here: the first toLocaleString() of a page loads the
 * locale data, a 20-30 ms pause on the main thread.
 */
/** @param {number} n */
export const num = (n) => (Math.abs(n) < 10000 ? String(n) : Number.isSafeInteger(n) ? String(n).replace(/\B(?=(\d{3})+$)/g, ',') : n.toLocaleString('en-US'));
/** @param {number} n @param {string} one @param {string} [many] */
export const plural = (n, one, many = `${one}s`) => `${num(n)} ${n === 1 ? one : many}`;
/** A file size: "12 KB", "3.4 MB", "52 MB". */
/** @param {number} b */
export const MiB = (b) => (b < 1048576 ? `${Math.max(1, Math.round(b / 1024))} KB` : `${(b / 1048576).toFixed(b < 10485760 ? 1 : 0)} MB`);
/** @type {Record<string, string>} */
const ENTITIES = { '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' };
/** @param {unknown} s */
export const escapeHtml = (s) => String(s).replace(/[&<>"]/g, (c) => ENTITIES[c]);

/**
 * What was thrown, as an object whose fields may be read (anything else
 * reads as one without fields): the page's errors are MagcalError or Error,
 * but a catch sees unknown.
 * @param {unknown} e
 * @returns {{ code?: unknown, message?: unknown, name?: unknown,
 *   details?: { samples?: import('../index.d.ts').ParsedBatch } & Record<string, unknown> }}
 */
export const thrown = (e) => (typeof e === 'object' && e !== null ? e : {});
/** The message of what was thrown (a thrown string or value as its text). @param {unknown} e */
export const messageOf = (e) => String(thrown(e).message ?? e);
