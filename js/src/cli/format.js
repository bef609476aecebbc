/**
 * printf's %g and %f in JS, so the Node CLI prints the same digits as the
 * native one (JS's own number printing is shortest round-trip instead).
 * @module magcal/cli/format
 */

const special = (/** @type {number} */ v) => (Number.isNaN(v) ? 'nan' : v > 0 ? 'inf' : '-inf');

/** %.{prec}g. @param {number} v @param {number} prec */
export function fmtG(v, prec) {
  if (!Number.isFinite(v)) return special(v);
  if (v === 0) return Object.is(v, -0) ? '-0' : '0';
  const p = Math.max(prec, 1);
  const [m, e] = v.toExponential(p - 1).split('e');
  const exp = Number(e);
  const trim = (/** @type {string} */ s) => (s.includes('.') ? s.replace(/0+$/, '').replace(/\.$/, '') : s);
  if (exp < -4 || exp >= p) return `${trim(m)}e${exp < 0 ? '-' : '+'}${String(Math.abs(exp)).padStart(2, '0')}`;
  return trim(v.toFixed(p - 1 - exp));
}

/** %{width}.{prec}f. @param {number} v @param {number} prec @param {number} [width] */
export function fmtF(v, prec, width = 0) {
  const s = Number.isFinite(v) ? (Object.is(v, -0) || (v < 0 && Number(v.toFixed(prec)) === 0) ? '-' + Math.abs(v).toFixed(prec) : v.toFixed(prec)) : special(v);
  return s.padStart(width);
}

/** %{width}s / %{width}d. @param {string | number} v @param {number} width */
export const pad = (v, width) => String(v).padStart(width);
