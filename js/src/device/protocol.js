/**
 * Writing a calibration to the device: the magcal line protocol
 * (docs/device-protocol.md) and MotionCal's 68-byte calibration packet.
 * Pure JS, no wasm: the same bytes in the page, in Node (`magcal send`)
 * and in the golden file the C receiver (examples/firmware) is tested on.
 *
 * Line protocol, version 1 (ASCII, one line per message, '\n' ends it):
 *
 *     $MAGCAL,1,SET,<id>,<K00>,<K01>,<K10>,<K11>,<b0>,<b1>,<off>,<m0>,<m1>,<n0>,<n1>*<CRC>
 *     $MAGCAL,1,GET*<CRC>
 *     $MAGCAL,1,ACK,<id>,<packet CRC>*<CRC>          device: stored
 *     $MAGCAL,1,NAK,<code>*<CRC>                     device: refused (nothing stored)
 *     $MAGCAL,1,CAL,<id>,<packet CRC>,<K00>,...,<n1>*<CRC>   device: read-back
 *
 * <CRC> is CRC-32 (IEEE 802.3: reflected, polynomial 0xEDB88320, initial
 * value and final xor 0xFFFFFFFF) of the bytes between '$' and '*', as 8
 * upper-case hex digits. Numbers are the shortest decimal text that reads
 * back as the same double (strtod agrees); <off> is 1 with the azimuth
 * offset model (m, n) and 0 without it (m and n are then 0).
 *
 * Thread safety: pure functions of their arguments. Untrusted input:
 * parseLine() and decodeMotionCal() check everything they read and never
 * throw on device bytes (they return {ok: false, error}).
 * @module magcal/device
 */
import { MagcalError } from '../errors.js';

const bad = (/** @type {string} */ m) => { throw new MagcalError('INVALID_ARGUMENT', m); };

/** Protocol version sent in every line. */
export const PROTOCOL_VERSION = 1;
/** Longest line (bytes, without '\n') a receiver must accept; a longer one is refused with NAK LENGTH. */
export const MAX_LINE = 400;
/** A calibration id: 1 to 32 of [A-Za-z0-9._-]. */
export const ID_PATTERN = /^[A-Za-z0-9._-]{1,32}$/;
/** NAK codes a receiver sends, and what each means. */
export const NAK_CODES = {
  CRC: 'the checksum does not match the line (bytes lost or changed on the way)',
  FORMAT: 'the line is not a well-formed magcal message (fields missing, extra or unreadable)',
  VERSION: 'the protocol version is not one the device speaks',
  LENGTH: 'the line is longer than the device accepts',
  VALUE: 'a value is not finite, or K is singular',
  VERB: 'the device does not know this message',
  EMPTY: 'the device holds no calibration',
};

const TABLE = (() => {
  const t = new Uint32Array(256);
  for (let n = 0; n < 256; n++) {
    let c = n;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    t[n] = c >>> 0;
  }
  return t;
})();

/**
 * CRC-32 (IEEE 802.3) of bytes or of a string's UTF-8 bytes.
 * @param {Uint8Array | string} data @returns {number} unsigned 32-bit
 */
export function crc32(data) {
  const b = typeof data === 'string' ? new TextEncoder().encode(data) : data;
  let c = 0xffffffff;
  for (let i = 0; i < b.length; i++) c = TABLE[(c ^ b[i]) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

/**
 * CRC-16 as Adafruit_Sensor_Calibration computes it (reflected polynomial
 * 0xA001, initial 0xFFFF, no final xor: CRC-16/MODBUS).
 * @param {Uint8Array} b @returns {number}
 */
export function crc16(b) {
  let c = 0xffff;
  for (let i = 0; i < b.length; i++) {
    c ^= b[i];
    for (let k = 0; k < 8; k++) c = c & 1 ? (c >>> 1) ^ 0xa001 : c >>> 1;
  }
  return c & 0xffff;
}

const hex8 = (/** @type {number} */ v) => v.toString(16).toUpperCase().padStart(8, '0');

/** Shortest round-trip decimal of a finite double ("-0" as "0"). @param {number} v @param {string} what */
function num(v, what) {
  if (typeof v !== 'number' || !Number.isFinite(v)) bad(`${what} must be a finite number, got ${String(v)}`);
  return String(v);
}

/**
 * The twelve numbers a device stores, checked: K (row-major), b, whether
 * there is an azimuth offset, m and n (0 without one).
 * @param {{K: number[][], b: number[], azimuthOffset?: {m: number[], n: number[]} | null}} cal
 */
export function calibrationFields(cal) {
  if (!cal || typeof cal !== 'object') bad('a calibration {K, b, azimuthOffset?} is needed');
  const { K, b } = cal;
  if (!Array.isArray(K) || K.length !== 2 || !K.every((r) => Array.isArray(r) && r.length === 2)) bad('calibration.K must be 2x2');
  if (!Array.isArray(b) || b.length !== 2) bad('calibration.b must hold 2 numbers');
  const off = cal.azimuthOffset ?? null;
  if (off !== null && (!Array.isArray(off.m) || off.m.length !== 2 || !Array.isArray(off.n) || off.n.length !== 2))
    bad('calibration.azimuthOffset must be null or {m: [2], n: [2]}');
  const f = [num(K[0][0], 'K[0][0]'), num(K[0][1], 'K[0][1]'), num(K[1][0], 'K[1][0]'), num(K[1][1], 'K[1][1]'), num(b[0], 'b[0]'), num(b[1], 'b[1]'),
    off ? '1' : '0', off ? num(off.m[0], 'azimuthOffset.m[0]') : '0', off ? num(off.m[1], 'azimuthOffset.m[1]') : '0',
    off ? num(off.n[0], 'azimuthOffset.n[0]') : '0', off ? num(off.n[1], 'azimuthOffset.n[1]') : '0'];
  const det = K[0][0] * K[1][1] - K[0][1] * K[1][0];
  if (!(Number.isFinite(det) && det !== 0)) bad('calibration.K is singular (det K = 0): it cannot be stored');
  return f;
}

/**
 * The calibration's default id: 8 hex digits of the CRC-32 of its numbers
 * as the SET line carries them, so one calibration has one id everywhere
 * (page, CLI, C header) and two different ones differ.
 * @param {Parameters<typeof calibrationFields>[0]} cal @returns {string}
 */
export function calibrationId(cal) {
  return hex8(crc32(calibrationFields(cal).join(',')));
}

/** `body` framed as `$body*CRC\n`. @param {string} body */
export const frame = (body) => `$${body}*${hex8(crc32(body))}\n`;

/**
 * The SET line that stores `cal` on the device (with its '\n').
 * @param {Parameters<typeof calibrationFields>[0]} cal
 * @param {{id?: string}} [options] id: default calibrationId(cal)
 * @returns {{line: string, bytes: Uint8Array, id: string, crc: string}} crc: the packet's CRC (the ACK names it)
 */
export function encodeSet(cal, options = {}) {
  const fields = calibrationFields(cal);
  const id = options.id ?? hex8(crc32(fields.join(',')));
  if (typeof id !== 'string' || !ID_PATTERN.test(id)) bad(`calibration id must be 1 to 32 of A-Z a-z 0-9 . _ -, got '${String(id)}'`);
  const body = `MAGCAL,${PROTOCOL_VERSION},SET,${id},${fields.join(',')}`;
  const line = frame(body);
  if (line.length - 1 > MAX_LINE) bad(`the SET line is ${line.length - 1} bytes, more than ${MAX_LINE}`);
  return { line, bytes: new TextEncoder().encode(line), id, crc: hex8(crc32(body)) };
}

/** The GET line (read-back request), with its '\n'. */
export const encodeGet = () => frame(`MAGCAL,${PROTOCOL_VERSION},GET`);

/**
 * Reads one line a device sent (with or without '\r'/'\n'). Lines that are
 * not magcal messages (the device's sample output) give {ok: false,
 * error: 'not a magcal message'}; never throws.
 * @param {string} text
 * @returns {{ok: true, verb: string, fields: string[]} | {ok: false, error: string}}
 */
export function parseLine(text) {
  const s = String(text).replace(/\r?\n?$/, '');
  if (!s.startsWith('$MAGCAL,')) return { ok: false, error: 'not a magcal message' };
  if (s.length > MAX_LINE) return { ok: false, error: `line longer than ${MAX_LINE} bytes` };
  const star = s.lastIndexOf('*');
  if (star < 0 || s.length - star !== 9 || !/^[0-9A-F]{8}$/.test(s.slice(star + 1))) return { ok: false, error: 'no *CRC (8 hex digits) at the end' };
  const body = s.slice(1, star);
  if (hex8(crc32(body)) !== s.slice(star + 1)) return { ok: false, error: `checksum mismatch (got ${s.slice(star + 1)}, the line gives ${hex8(crc32(body))})` };
  const parts = body.split(',');
  if (parts[1] !== String(PROTOCOL_VERSION)) return { ok: false, error: `protocol version ${parts[1]}, expected ${PROTOCOL_VERSION}` };
  return { ok: true, verb: parts[2] ?? '', fields: parts.slice(3) };
}

/**
 * Checks a read-back (CAL) against what was sent: the id, the packet CRC
 * and each number within float precision (a device may store float):
 * |got - sent| <= 2^-23 |sent| (+ the smallest normal float).
 * @param {{verb: string, fields: string[]}} reply parsed CAL line
 * @param {{id: string, crc: string, line: string}} sent encodeSet()'s result
 * @returns {{ok: boolean, problems: string[], values: number[]}}
 */
export function checkReadBack(reply, sent) {
  const problems = [];
  const f = reply.fields;
  if (reply.verb !== 'CAL' || f.length !== 13) return { ok: false, problems: [`expected CAL with 13 fields, got ${reply.verb} with ${f.length}`], values: [] };
  if (f[0] !== sent.id) problems.push(`id ${f[0]}, sent ${sent.id}`);
  if (f[1] !== sent.crc) problems.push(`packet CRC ${f[1]}, sent ${sent.crc}`);
  const want = sent.line.slice(1, sent.line.lastIndexOf('*')).split(',').slice(4).map(Number);
  const values = f.slice(2).map(Number);
  const names = ['K00', 'K01', 'K10', 'K11', 'b0', 'b1', 'off', 'm0', 'm1', 'n0', 'n1'];
  values.forEach((v, i) => {
    const w = want[i];
    if (!(Math.abs(v - w) <= 2 ** -23 * Math.abs(w) + 1.1754944e-38)) problems.push(`${names[i]} read back ${f[i + 2]}, sent ${w}`);
  });
  return { ok: problems.length === 0, problems, values };
}

/**
 * A 2-D calibration in MotionCal's 68-byte packet, as Adafruit's
 * Adafruit_Sensor_Calibration stores and reads it: 0x75 0x54, 16 float32
 * little-endian (accel zero-g [3], gyro zero-rate [3], hard iron [3], field
 * strength, soft iron [0][0], [1][1], [2][2], [0][1], [0][2], [1][2]), CRC-16
 * (crc16()) of the first 66 bytes, low byte first. MotionCal's soft iron is
 * symmetric: K is split as K = R S (polar decomposition, R a rotation) and S
 * is sent; R only turns the calibrated roll by a constant (`droppedRotationDeg`,
 * which a roll zero absorbs). hard iron = (b0, b1, 0), soft iron z row/column
 * = (0, 0, 1), field = `fieldStrength` (default the report's output radius, or 1).
 * The azimuth offset model has no field: a calibration with one is refused.
 * @param {{K: number[][], b: number[], azimuthOffset?: unknown, report?: {outputRadius?: number}}} cal
 * @param {{fieldStrength?: number}} [options]
 * @returns {{bytes: Uint8Array, droppedRotationDeg: number, softIron: number[][]}}
 */
export function encodeMotionCal(cal, options = {}) {
  calibrationFields(cal);
  if (cal.azimuthOffset) bad("MotionCal's packet has no field for the azimuth offset model (m, n): use the magcal encoding, or calibrate without an azimuth offset");
  const [[a, b2], [c, d]] = cal.K;
  // Polar decomposition of a 2x2: R = rotation by atan2(c - b, a + d).
  const t = Math.atan2(c - b2, a + d);
  const ct = Math.cos(t), st = Math.sin(t);
  // S = R^T K
  const s00 = ct * a + st * c, s01 = ct * b2 + st * d, s11 = -st * b2 + ct * d;
  const field = options.fieldStrength ?? cal.report?.outputRadius ?? 1;
  if (!Number.isFinite(field) || field <= 0) bad(`fieldStrength must be a finite positive number, got ${String(field)}`);
  const vals = [0, 0, 0, 0, 0, 0, cal.b[0], cal.b[1], 0, field, s00, s11, 1, s01, 0, 0];
  const buf = new Uint8Array(68);
  const dv = new DataView(buf.buffer);
  buf[0] = 0x75, buf[1] = 0x54;
  vals.forEach((v, i) => {
    if (Math.abs(v) > 3.4028234e38) bad(`a MotionCal value (${v}) does not fit a float32`);
    dv.setFloat32(2 + 4 * i, v, true);
  });
  const crc = crc16(buf.subarray(0, 66));
  buf[66] = crc & 0xff, buf[67] = crc >> 8;
  return { bytes: buf, droppedRotationDeg: (t * 180) / Math.PI, softIron: [[s00, s01], [s01, s11]] };
}

/**
 * Reads a MotionCal packet back (what Adafruit's loadCalibration() checks:
 * the two header bytes and a CRC-16 over all 68 bytes that comes out 0).
 * @param {Uint8Array} bytes
 * @returns {{ok: true, hardIron: number[], field: number, softIron: number[][]} | {ok: false, error: string}}
 */
export function decodeMotionCal(bytes) {
  if (!(bytes instanceof Uint8Array) || bytes.length !== 68) return { ok: false, error: 'a MotionCal packet is 68 bytes' };
  if (bytes[0] !== 0x75 || bytes[1] !== 0x54) return { ok: false, error: 'no 0x75 0x54 header' };
  if (crc16(bytes) !== 0) return { ok: false, error: 'CRC-16 mismatch' };
  const dv = new DataView(bytes.buffer, bytes.byteOffset, 68);
  const v = Array.from({ length: 16 }, (_, i) => dv.getFloat32(2 + 4 * i, true));
  return { ok: true, hardIron: v.slice(6, 9), field: v[9], softIron: [[v[10], v[13], v[14]], [v[13], v[11], v[15]], [v[14], v[15], v[12]]] };
}
