// Types of `magcal/device`: writing a calibration to the firmware
// (docs/device-protocol.md). The core's encoder, compiled to wasm as
// dist/magcal_device.mjs and loaded when the module is first imported;
// browser and Node.

/** What the encoders read from a calibration (a Calibration of `magcal` fits). */
export interface DeviceCalibration {
  K: number[][];
  b: number[];
  azimuthOffset?: { m: number[]; n: number[] } | null;
  /** The roll correction; sent by protocol version 2 only. */
  correction?: { order: number; constantDeg: number; sinDeg: number[]; cosDeg: number[] } | null;
  options?: { method?: string; fit?: string };
  report?: { outputRadius?: number; quality?: { grade?: string } };
}

export const PROTOCOL_VERSION: number;
/** The version of a SET that carries the roll correction (2). */
export const PROTOCOL_VERSION_CORRECTION: number;
/** Longest line a receiver accepts, without '\n' (version 1, version 2). */
export const MAX_LINE: number;
export const MAX_LINE_V2: number;
/** 1 to 32 of [A-Za-z0-9._-]. */
export const ID_PATTERN: RegExp;
/** NAK codes and their meaning. */
export const NAK_CODES: Record<'CRC' | 'FORMAT' | 'VERSION' | 'LENGTH' | 'VALUE' | 'VERB' | 'EMPTY', string>;

/** CRC-32 (IEEE 802.3) of bytes or of a string's UTF-8 bytes. */
export function crc32(data: Uint8Array | string): number;
/** CRC-16/MODBUS (0xA001 reflected, init 0xFFFF), as Adafruit_Sensor_Calibration. */
export function crc16(bytes: Uint8Array): number;
/** The 11 numeric fields of a SET line, as text; throws INVALID_ARGUMENT on a non-finite value or singular K. */
export function calibrationFields(cal: DeviceCalibration): string[];
/** 8 hex digits: CRC-32 of the calibration's numbers. */
export function calibrationId(cal: DeviceCalibration): string;
/** `$body*CRC\n`. */
export function frame(body: string): string;
/** The SET line (with '\n'), its bytes, the id and the packet CRC the ACK names. */
export function encodeSet(cal: DeviceCalibration, options?: { id?: string; version?: 1 | 2; deviceVersion?: 0 | 1 | 2 }): { line: string; bytes: Uint8Array; id: string; crc: string; version: number };
/** After a NAK to a SET: send it again in version 1 (the correction left on the host)? The core's rule. */
export function fallbackAfterNak(sentVersion: number, deviceVersion: 0 | 1 | 2, code: string, correctionOrder: number): { retryV1: boolean; note: string };
/** The GET (read-back) line, with '\n'. */
export function encodeGet(): string;
/** One received line; never throws. */
export function parseLine(text: string): { ok: true; version: number; verb: string; fields: string[] } | { ok: false; error: string };
/** A CAL read-back against what was sent (values within float precision). */
export function checkReadBack(reply: { verb: string; fields: string[] }, sent: { id: string; crc: string; line: string }): { ok: boolean; problems: string[]; values: number[] };
/** MotionCal's 68-byte packet (K split as R S, S sent); throws for a calibration with an azimuth offset. */
export function encodeMotionCal(cal: DeviceCalibration, options?: { fieldStrength?: number }): { bytes: Uint8Array; droppedRotationDeg: number; softIron: number[][] };
export function decodeMotionCal(bytes: Uint8Array): { ok: true; hardIron: number[]; field: number; softIron: number[][] } | { ok: false; error: string };

/** Received bytes as lines. */
export class LineQueue {
  constructor(maxLine?: number);
  push(chunk: Uint8Array | string): void;
  /** The next line, or null after `ms` without one. */
  next(ms: number): Promise<string | null>;
}

export interface SendResult {
  ok: boolean;
  encoding: 'magcal' | 'motioncal';
  sent: Uint8Array;
  id?: string;
  crc?: string;
  /** Where it ended: 'sent' (no or unreadable answer), 'ack', 'readback'. */
  stage: string;
  /** NAK code, TIMEOUT, BAD_REPLY or MISMATCH when not ok. */
  code?: string;
  message: string;
  readBack?: { ok: boolean; problems: string[]; values: number[] };
  /** The ACK was lost or unreadable, and the read-back showed the calibration stored. */
  ackLost?: boolean;
  droppedRotationDeg?: number;
  /** The protocol version of the SET that ended it. */
  version?: number;
  /** Sent again in version 1 after the device refused version 2 (note: the correction stays on the host). */
  fallback?: { from: number; code: string; note: string };
}

/** GET: the calibration the device holds, changing nothing. */
export function readCalibration(
  link: { write: (bytes: Uint8Array) => Promise<void>; lines: LineQueue },
  options?: { timeoutMs?: number },
): Promise<{ ok: boolean; empty: boolean; id?: string; crc?: string; values?: number[]; reply?: unknown; message: string }>;

/** SET, ACK/NAK, GET and compare; lines other than magcal messages are skipped. */
export function sendCalibration(
  link: { write: (bytes: Uint8Array) => Promise<void>; lines: LineQueue },
  cal: DeviceCalibration,
  options?: { id?: string; encoding?: 'magcal' | 'motioncal'; timeoutMs?: number; readBack?: boolean; deviceVersion?: 0 | 1 | 2 },
): Promise<SendResult>;

/** The calibration as a C header: include guard, K, b, the azimuth offset, provenance. */
export function calibrationHeaderFile(cal: DeviceCalibration, options?: { prefix?: string; id?: string; date?: Date | string }): string;
