/**
 * JSON text with round-trip doubles that keeps what JSON.stringify loses:
 * -0 is written "-0" (JSON.parse reads it back as -0), so a calibration
 * survives toJSON/fromJSON bit for bit. NaN and infinities become null, as
 * in the native writer. Arrays of numbers stay on one line for readability.
 * @module magcal/json-text
 */

/** @param {number} v */
const num = (v) => (Number.isFinite(v) ? (Object.is(v, -0) ? '-0' : String(v)) : 'null');

/**
 * @param {unknown} v
 * @param {string} pad current indentation
 * @returns {string}
 */
function write(v, pad) {
  if (v === null || v === undefined) return 'null';
  if (typeof v === 'number') return num(v);
  if (typeof v === 'boolean') return v ? 'true' : 'false';
  if (typeof v === 'string') return JSON.stringify(v);
  const inner = pad + '  ';
  if (Array.isArray(v) || ArrayBuffer.isView(v)) {
    const a = Array.from(/** @type {ArrayLike<unknown>} */ (v));
    if (a.length === 0) return '[]';
    if (a.every((e) => typeof e === 'number' || (Array.isArray(e) && e.every((f) => typeof f === 'number'))))
      return '[' + a.map((e) => write(e, inner)).join(', ') + ']';
    return '[\n' + a.map((e) => inner + write(e, inner)).join(',\n') + '\n' + pad + ']';
  }
  const entries = Object.entries(/** @type {object} */ (v)).filter(([, e]) => e !== undefined);
  if (entries.length === 0) return '{}';
  return '{\n' + entries.map(([k, e]) => inner + JSON.stringify(k) + ': ' + write(e, inner)).join(',\n') + '\n' + pad + '}';
}

/**
 * @param {unknown} value plain data (objects, arrays, numbers, strings, booleans, null)
 * @returns {string} pretty JSON text ending with a newline
 */
export function toJSONText(value) {
  return write(value, '') + '\n';
}
