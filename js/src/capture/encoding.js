/**
 * Bit-exact encoding of sample columns: doubles travel as base64 of their
 * little-endian IEEE bytes, because decimal JSON drops -0 and NaN and costs
 * about twice the characters (storage quotas count characters).
 * @module magcal/capture/encoding
 */

const ALPHABET = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/';
const LOOKUP = new Int16Array(128).fill(-1);
for (let i = 0; i < ALPHABET.length; i++) LOOKUP[ALPHABET.charCodeAt(i)] = i;
const LITTLE = new Uint8Array(new Float64Array([1]).buffer)[7] === 0x3f;

/**
 * The little-endian bytes of doubles (a copy on big-endian hosts only).
 * @param {Float64Array} values
 * @returns {Uint8Array}
 */
function leBytes(values) {
  if (LITTLE) return new Uint8Array(values.buffer, values.byteOffset, values.byteLength);
  const out = new Uint8Array(values.length * 8);
  const dv = new DataView(out.buffer);
  for (let i = 0; i < values.length; i++) dv.setFloat64(8 * i, values[i], true);
  return out;
}

/**
 * @param {Float64Array} values
 * @returns {string} base64 of the little-endian bytes
 */
export function encodeDoubles(values) {
  const b = leBytes(values);
  const parts = [];
  let chunk = '';
  let i = 0;
  for (; i + 2 < b.length; i += 3) {
    const n = (b[i] << 16) | (b[i + 1] << 8) | b[i + 2];
    chunk += ALPHABET[n >> 18] + ALPHABET[(n >> 12) & 63] + ALPHABET[(n >> 6) & 63] + ALPHABET[n & 63];
    // Joining short pieces keeps string building linear on every engine.
    if (chunk.length >= 8192) parts.push(chunk), (chunk = '');
  }
  const rest = b.length - i;
  if (rest === 1) {
    const n = b[i] << 16;
    chunk += ALPHABET[n >> 18] + ALPHABET[(n >> 12) & 63] + '==';
  } else if (rest === 2) {
    const n = (b[i] << 16) | (b[i + 1] << 8);
    chunk += ALPHABET[n >> 18] + ALPHABET[(n >> 12) & 63] + ALPHABET[(n >> 6) & 63] + '=';
  }
  parts.push(chunk);
  return parts.join('');
}

/**
 * @param {string} text base64 written by encodeDoubles
 * @param {number} count doubles expected
 * @param {(msg: string) => never} fail called with a message on malformed input
 * @returns {Float64Array}
 */
export function decodeDoubles(text, count, fail) {
  if (typeof text !== 'string') fail(`must be a base64 string, got ${text === null ? 'null' : typeof text}`);
  const bytes = count * 8;
  const expected = 4 * Math.ceil(bytes / 3);
  if (text.length !== expected) fail(`holds ${text.length} base64 characters, expected ${expected} for ${count} samples`);
  const out = new Uint8Array(bytes);
  let o = 0;
  for (let i = 0; i < text.length; i += 4) {
    let n = 0;
    for (let k = 0; k < 4; k++) {
      const c = text.charCodeAt(i + k);
      const v = c === 61 && i + 4 === text.length && k >= 2 ? 0 : c < 128 ? LOOKUP[c] : -1;
      if (v < 0) fail(`is not valid base64 at character ${i + k}`);
      n = (n << 6) | v;
    }
    if (o < bytes) out[o++] = n >> 16;
    if (o < bytes) out[o++] = (n >> 8) & 255;
    if (o < bytes) out[o++] = n & 255;
  }
  if (LITTLE) return new Float64Array(out.buffer);
  const dv = new DataView(out.buffer);
  const values = new Float64Array(count);
  for (let i = 0; i < count; i++) values[i] = dv.getFloat64(8 * i, true);
  return values;
}

/**
 * FNV-1a (32 bit) over the little-endian bytes of several columns: a cheap
 * fingerprint to prove two sessions hold the same samples bit for bit.
 * @param {Float64Array[]} columns
 * @param {number} [hash] running value
 * @returns {number}
 */
export function fnv1a(columns, hash = 0x811c9dc5) {
  let h = hash >>> 0;
  for (const col of columns) {
    const b = leBytes(col);
    for (let i = 0; i < b.length; i++) {
      h ^= b[i];
      h = Math.imul(h, 0x01000193) >>> 0;
    }
  }
  return h;
}
