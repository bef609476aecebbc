/**
 * Writing a calibration to the device: the magcal line protocol
 * (docs/device-protocol.md) and MotionCal's 68-byte calibration packet.
 * Every byte comes from the core's encoder (core/src/device, bound in
 * wasm/bind_device.cpp as the small module dist/magcal_device.mjs, loaded
 * when this module is first imported), so the page, `magcal send`, the C ABI
 * and Python send the same bytes; this file only checks the JS shapes and
 * turns the core's refusals into MagcalError.
 *
 * Thread safety: pure functions of their arguments. Untrusted input:
 * parseLine() and decodeMotionCal() check everything they read and never
 * throw on device bytes (they return {ok: false, error}).
 * @module magcal/device
 */
import { MagcalError } from '../errors.js';
import { loadDeviceModule } from './load.js';

const dev = await loadDeviceModule();
const bad = (/** @type {string} */ m) => { throw new MagcalError('INVALID_ARGUMENT', m); };
const LIMITS = dev.limits();

/** Protocol version of every line but a SET with a roll correction. */
export const PROTOCOL_VERSION = /** @type {number} */ (LIMITS.protocolVersion);
/** Protocol version of a SET that carries the roll correction. */
export const PROTOCOL_VERSION_CORRECTION = /** @type {number} */ (LIMITS.protocolVersionCorrection);
/** Longest line (bytes, without '\n') a receiver must accept; a longer one is refused with NAK LENGTH. */
export const MAX_LINE = /** @type {number} */ (LIMITS.maxLine);
/** The same for a version-2 receiver. */
export const MAX_LINE_V2 = /** @type {number} */ (LIMITS.maxLineV2);
/** Highest order of the roll correction (the core's limits::max_roll_correction_order). */
export const MAX_CORRECTION_ORDER = /** @type {number} */ (LIMITS.maxCorrectionOrder);
/** A calibration id: 1 to MAX_ID of [A-Za-z0-9._-] (the core's valid_id). */
export const ID_PATTERN = new RegExp(`^[A-Za-z0-9._-]{1,${LIMITS.maxId}}$`);
/** NAK codes a receiver sends, and what each means (the core's table). */
export const NAK_CODES = Object.freeze(/** @type {Record<string, string>} */ (dev.nakCodes()));

/** @param {Uint8Array | string} data */
const bytesOf = (data) => (typeof data === 'string' ? new TextEncoder().encode(data) : data);
/** CRC-32 (IEEE 802.3) of bytes or of a string's UTF-8 bytes. @param {Uint8Array | string} data @returns {number} */
export const crc32 = (data) => dev.crc32(bytesOf(data)) >>> 0;
/** CRC-16/MODBUS, as Adafruit_Sensor_Calibration computes it. @param {Uint8Array} b @returns {number} */
export const crc16 = (b) => dev.crc16(b);

/**
 * @typedef {{order: number, constantDeg: number, sinDeg: number[], cosDeg: number[]}} Correction
 * @typedef {{K: number[][], b: number[], azimuthOffset?: {m: number[], n: number[]} | null, correction?: Correction | null}} DeviceCalibration
 */

/** @param {any} c @returns {Correction | null} */
function correctionArg(c) {
  if (c == null || c.order === 0) return null;
  const list = (/** @type {unknown} */ v, /** @type {string} */ name) => {
    if (!Array.isArray(v) || v.length !== c.order) bad(`calibration.correction.${name} must be an array of ${c.order} numbers`);
    return v.map((x) => (typeof x === 'number' ? x : NaN));
  };
  if (typeof c !== 'object' || !Number.isInteger(c.order) || c.order < 0) bad('calibration.correction must be null or {order, constantDeg, sinDeg, cosDeg}');
  return { order: c.order, constantDeg: typeof c.constantDeg === 'number' ? c.constantDeg : NaN, sinDeg: list(c.sinDeg, 'sinDeg'), cosDeg: list(c.cosDeg, 'cosDeg') };
}

/**
 * The calibration as the core's arguments: K row-major, b, [m0, m1, n0, n1] or null.
 * @param {DeviceCalibration} cal
 */
function coreArgs(cal) {
  if (!cal || typeof cal !== 'object') bad('a calibration {K, b, azimuthOffset?} is needed');
  const { K, b } = cal;
  if (!Array.isArray(K) || K.length !== 2 || !K.every((r) => Array.isArray(r) && r.length === 2)) bad('calibration.K must be 2x2');
  if (!Array.isArray(b) || b.length !== 2) bad('calibration.b must hold 2 numbers');
  const off = cal.azimuthOffset ?? null;
  if (off !== null && (!Array.isArray(off.m) || off.m.length !== 2 || !Array.isArray(off.n) || off.n.length !== 2))
    bad('calibration.azimuthOffset must be null or {m: [2], n: [2]}');
  const num = (/** @type {unknown} */ v) => (typeof v === 'number' ? v : NaN);
  return [[K[0][0], K[0][1], K[1][0], K[1][1]].map(num), b.map(num), off ? [off.m[0], off.m[1], off.n[0], off.n[1]].map(num) : null];
}
/** @param {{ok: boolean, message?: string}} r */
const checked = (r) => (r.ok ? r : bad(/** @type {string} */ (r.message)));

/**
 * The eleven numbers a device stores, as the SET line writes them: K
 * (row-major), b, whether there is an azimuth offset, m and n (0 without one).
 * @param {DeviceCalibration} cal @returns {string[]}
 */
export const calibrationFields = (cal) => checked(dev.calibrationFields(...coreArgs(cal))).fields;

/**
 * The calibration's default id: 8 hex digits of the CRC-32 of its numbers
 * as the SET line carries them, so one calibration has one id everywhere.
 * @param {DeviceCalibration} cal @returns {string}
 */
export const calibrationId = (cal) => checked(dev.encodeSet(...coreArgs(cal), correctionArg(cal.correction), '', 1, 0)).id;

/** `body` framed as `$body*CRC\n`. @param {string} body @returns {string} */
export const frame = (body) => dev.frame(body);

/**
 * The SET line that stores `cal` on the device (with its '\n').
 * @param {DeviceCalibration} cal
 * @param {{id?: string, version?: 1 | 2, deviceVersion?: 0 | 1 | 2}} [options] id: default calibrationId(cal);
 *   version: default the core's choice (2 with a correction unless deviceVersion is 1); deviceVersion: 0 not known
 * @returns {{line: string, bytes: Uint8Array, id: string, crc: string, version: number}} crc: the packet's CRC (the ACK names it)
 */
export function encodeSet(cal, options = {}) {
  const id = options.id ?? '';
  if (typeof id !== 'string' || (options.id !== undefined && id === '')) bad(`calibration id must be 1 to 32 of A-Z a-z 0-9 . _ -, got '${String(options.id)}'`);
  const version = options.version ?? 0;
  const device = options.deviceVersion ?? 0;
  if (![0, 1, 2].includes(version) || ![0, 1, 2].includes(device)) bad(`version and deviceVersion must be 1 or 2, got ${String(options.version)}, ${String(options.deviceVersion)}`);
  const r = checked(dev.encodeSet(...coreArgs(cal), correctionArg(cal.correction), id, version, device));
  return { line: r.line, bytes: new TextEncoder().encode(r.line), id: r.id, crc: r.crc, version: r.version };
}

/**
 * After a NAK to a SET: whether to send it again in version 1, the core's
 * rule (magcal::device::fallback_after_nak). note: what to tell the user.
 * @param {number} sentVersion @param {0 | 1 | 2} deviceVersion 0: not known
 * @param {string} code @param {number} correctionOrder
 * @returns {{retryV1: boolean, note: string}}
 */
export const fallbackAfterNak = (sentVersion, deviceVersion, code, correctionOrder) => dev.fallbackAfterNak(sentVersion, deviceVersion, String(code), correctionOrder);

/** The GET line (read-back request), with its '\n'. @returns {string} */
export const encodeGet = () => dev.encodeGet();

/**
 * Reads one line a device sent (with or without '\r'/'\n'). Lines that are
 * not magcal messages (the device's sample output) give {ok: false,
 * error: 'not a magcal message'}; never throws.
 * @param {string} text
 * @returns {{ok: true, version: number, verb: string, fields: string[]} | {ok: false, error: string}}
 */
export const parseLine = (text) => dev.parseLine(String(text));

/**
 * Checks a read-back (CAL) against what was sent: the id, the packet CRC
 * and each number within float precision (a device may store float).
 * @param {{verb: string, fields: string[]}} reply parsed CAL line
 * @param {{id: string, crc: string, line: string}} sent encodeSet()'s result
 * @returns {{ok: boolean, problems: string[], values: number[]}}
 */
export const checkReadBack = (reply, sent) => dev.checkReadBack({ verb: reply.verb, fields: reply.fields }, { line: sent.line, id: sent.id, crc: sent.crc });

/**
 * A 2-D calibration in MotionCal's 68-byte packet (Adafruit_Sensor_Calibration's
 * layout; the core's encode_motioncal says what goes where). K = R S: S is
 * sent, the rotation R left out (`droppedRotationDeg`). field = `fieldStrength`
 * (default the report's output radius, or 1). A calibration with an azimuth
 * offset model is refused (the packet has no field for it).
 * @param {DeviceCalibration & {report?: {outputRadius?: number}}} cal
 * @param {{fieldStrength?: number}} [options]
 * @returns {{bytes: Uint8Array, droppedRotationDeg: number, softIron: number[][]}}
 */
export function encodeMotionCal(cal, options = {}) {
  const field = options.fieldStrength ?? cal?.report?.outputRadius ?? 1;
  const r = checked(dev.encodeMotionCal(...coreArgs(cal), typeof field === 'number' ? field : NaN));
  const [s00, s01, s11] = r.softIron;
  return { bytes: Uint8Array.from(r.bytes), droppedRotationDeg: r.droppedRotationDeg, softIron: [[s00, s01], [s01, s11]] };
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
