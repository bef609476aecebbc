/**
 * Sending a calibration over a byte link and checking what the device
 * answers (docs/device-protocol.md): SET, wait for ACK or NAK, then GET and
 * compare the read-back. Transport-free: the page adapts a Web Serial port,
 * `magcal send` a serialport port. Lines that are not magcal messages (the
 * device keeps printing samples) are skipped.
 * @module magcal/device/exchange
 */
import { MagcalError } from '../errors.js';
import { encodeSet, encodeGet, encodeMotionCal, parseLine, checkReadBack, fallbackAfterNak, NAK_CODES } from './protocol.js';

/**
 * Splits received bytes into lines; `next(ms)` resolves to the next line
 * (without '\r\n') or null after `ms` without one. A line longer than
 * `maxLine` bytes is cut there (its rest is dropped up to the next '\n').
 * Not for concurrent next() calls.
 */
export class LineQueue {
  constructor(maxLine = 4096) {
    this.maxLine = maxLine;
    /** @type {string[]} */
    this.lines = [];
    this.partial = '';
    this.skipping = false;
    this.decoder = new TextDecoder('utf-8', { fatal: false });
    /** @type {(() => void) | null} */
    this.wake = null;
  }

  /** @param {Uint8Array | string} chunk */
  push(chunk) {
    const text = typeof chunk === 'string' ? chunk : this.decoder.decode(chunk, { stream: true });
    const parts = (this.partial + text).split('\n');
    this.partial = parts.pop() ?? '';
    for (const p of parts) {
      if (!this.skipping) this.lines.push(p.replace(/\r$/, ''));
      this.skipping = false;
    }
    if (this.partial.length > this.maxLine) {
      if (!this.skipping) this.lines.push(this.partial.slice(0, this.maxLine));
      this.partial = '';
      this.skipping = true;
    }
    if (this.lines.length && this.wake) this.wake();
  }

  /** @param {number} ms @returns {Promise<string | null>} */
  async next(ms) {
    if (this.lines.length) return /** @type {string} */ (this.lines.shift());
    /** @type {any} */
    let timer;
    await new Promise((r) => {
      this.wake = () => r(undefined);
      timer = setTimeout(r, ms);
    });
    clearTimeout(timer);
    this.wake = null;
    return this.lines.length ? /** @type {string} */ (this.lines.shift()) : null;
  }
}

/**
 * The next magcal message within `ms` (other lines skipped; a magcal line
 * that fails its checksum is returned as {ok: false}).
 * @param {LineQueue} q @param {number} ms
 */
async function nextMessage(q, ms) {
  const end = Date.now() + ms;
  for (;;) {
    const left = end - Date.now();
    if (left <= 0) return null;
    const line = await q.next(left);
    if (line === null) return null;
    const p = parseLine(line);
    if (p.ok || p.error !== 'not a magcal message') return { ...p, line };
  }
}

/**
 * Sends a calibration and checks the device's answer.
 * @param {{write: (bytes: Uint8Array) => Promise<void>, lines: LineQueue}} link
 *   write: sends bytes; lines: what the device sends back, pushed by the caller
 * @param {Parameters<typeof encodeSet>[0]} cal
 * @param {{id?: string, encoding?: 'magcal' | 'motioncal', timeoutMs?: number, readBack?: boolean, deviceVersion?: 0 | 1 | 2}} [options]
 *   timeoutMs: for each answer (default 2000); readBack: send GET after ACK (default true);
 *   deviceVersion: the protocol version the device speaks, 0 (default) not known. A calibration with a
 *   roll correction goes out in version 2 unless the device speaks 1; a version-1 device's refusal of it
 *   (fallbackAfterNak) sends it again in version 1, the correction left on the host (`fallback.note`).
 * @returns {Promise<{ok: boolean, encoding: string, sent: Uint8Array, id?: string, crc?: string, stage: string,
 *   code?: string, message: string, readBack?: ReturnType<typeof checkReadBack>, droppedRotationDeg?: number}>}
 *   ok: stored and (with readBack) read back equal; stage: where it ended (sent, ack, readback);
 *   code: the NAK code, TIMEOUT or MISMATCH when not ok
 */
export async function sendCalibration(link, cal, options = {}) {
  if (!link || typeof link.write !== 'function' || !(link.lines instanceof LineQueue))
    throw new MagcalError('INVALID_ARGUMENT', 'sendCalibration needs a link {write(bytes), lines: LineQueue}');
  const timeoutMs = options.timeoutMs ?? 2000;
  if (!(timeoutMs > 0 && timeoutMs <= 600_000)) throw new MagcalError('INVALID_ARGUMENT', `timeoutMs must be in (0, 600000], got ${String(options.timeoutMs)}`);
  if (options.encoding === 'motioncal') {
    // Adafruit's receiver answers nothing the protocol defines: sent is all we know.
    const mc = encodeMotionCal(cal);
    await link.write(mc.bytes);
    return { ok: true, encoding: 'motioncal', sent: mc.bytes, stage: 'sent', droppedRotationDeg: mc.droppedRotationDeg,
      message: `sent the 68-byte MotionCal packet (no acknowledgement in that protocol; a rotation of ${mc.droppedRotationDeg.toFixed(4)} deg was left out)` };
  }
  if (options.encoding !== undefined && options.encoding !== 'magcal') throw new MagcalError('INVALID_ARGUMENT', `encoding must be 'magcal' or 'motioncal', got '${String(options.encoding)}'`);
  const deviceVersion = options.deviceVersion ?? 0;
  const set = encodeSet(cal, { id: options.id, deviceVersion });
  const first = await sendSet(link, set, options, timeoutMs);
  if (first.ok || first.stage !== 'ack' || !first.code) return first;
  // A version-1 receiver refuses the correction's packet: the core decides
  // whether that refusal means "send it again without the correction".
  const fb = fallbackAfterNak(set.version, deviceVersion, first.code, cal.correction?.order ?? 0);
  if (!fb.retryV1) return first;
  const again = await sendSet(link, encodeSet(cal, { id: set.id, version: 1 }), options, timeoutMs);
  return { ...again, fallback: { from: set.version, code: first.code, note: fb.note }, message: `${again.message}; ${fb.note}` };
}

/**
 * One SET (already encoded) and what the device answers to it.
 * @param {{write: (bytes: Uint8Array) => Promise<void>, lines: LineQueue}} link
 * @param {ReturnType<typeof encodeSet>} set
 * @param {{readBack?: boolean}} options @param {number} timeoutMs
 */
async function sendSet(link, set, options, timeoutMs) {
  const base = { encoding: 'magcal', sent: set.bytes, id: set.id, crc: set.crc, version: set.version };
  await link.write(set.bytes);
  const ack = await nextMessage(link.lines, timeoutMs);
  if (!ack || !ack.ok) {
    const lost = ack ? `the device's answer is unreadable: ${ack.error}` : `no answer from the device within ${timeoutMs} ms (is it running a magcal receiver?)`;
    const code = ack ? 'BAD_REPLY' : 'TIMEOUT';
    if (options.readBack === false) return { ...base, ok: false, stage: 'sent', code, message: lost };
    // The SET may have been stored with its ACK lost on the way back: the
    // read-back tells, instead of reporting "not stored" for a stored one.
    const held = await readCalibration(link, { timeoutMs });
    if (held.ok && !held.empty) {
      const rb = checkReadBack(held.reply, set);
      if (rb.ok) return { ...base, ok: true, stage: 'readback', ackLost: true, readBack: rb, message: `stored on the device as ${set.id}: ${ack ? 'the acknowledgement was unreadable' : 'the acknowledgement was lost'}, and the read-back equals what was sent` };
      return { ...base, ok: false, stage: 'sent', code, readBack: rb, message: `${lost}; the read-back shows the device holds ${held.id} (${held.crc}), not this calibration: not stored` };
    }
    return { ...base, ok: false, stage: 'sent', code, message: `${lost}; ${held.ok ? 'the read-back shows the device holds no calibration: not stored' : `the read-back failed too (${held.message}): whether it was stored is not known`}` };
  }
  if (ack.verb === 'NAK') {
    const code = ack.fields[0] ?? '?';
    return { ...base, ok: false, stage: 'ack', code, message: `the device refused the calibration: NAK ${code}, ${NAK_CODES[/** @type {keyof typeof NAK_CODES} */ (code)] ?? 'a code this host does not know'}; nothing was stored` };
  }
  if (ack.verb !== 'ACK' || ack.fields[0] !== set.id || ack.fields[1] !== set.crc)
    return { ...base, ok: false, stage: 'ack', code: 'MISMATCH', message: `the device acknowledged something else: ${ack.line}` };
  if (options.readBack === false) return { ...base, ok: true, stage: 'ack', message: `stored on the device as ${set.id} (acknowledged)` };
  await link.write(new TextEncoder().encode(encodeGet()));
  const cal2 = await nextMessage(link.lines, timeoutMs);
  if (!cal2) return { ...base, ok: false, stage: 'ack', code: 'TIMEOUT', message: `acknowledged, but no read-back within ${timeoutMs} ms` };
  if (!cal2.ok) return { ...base, ok: false, stage: 'ack', code: 'BAD_REPLY', message: `acknowledged, but the read-back is unreadable: ${cal2.error}` };
  const rb = checkReadBack(cal2, set);
  if (!rb.ok) return { ...base, ok: false, stage: 'readback', code: 'MISMATCH', readBack: rb, message: `the read-back differs from what was sent: ${rb.problems.join('; ')}` };
  return { ...base, ok: true, stage: 'readback', readBack: rb, message: `stored on the device as ${set.id} and read back equal (${rb.values.length} values within float precision)` };
}

/**
 * Reads the calibration the device holds (GET), without changing it.
 * @param {{write: (bytes: Uint8Array) => Promise<void>, lines: LineQueue}} link
 * @param {{timeoutMs?: number}} [options]
 * @returns {Promise<{ok: boolean, empty: boolean, id?: string, crc?: string, values?: number[], reply?: any, message: string}>}
 *   ok: the device answered readably; empty: it holds none (NAK EMPTY); values: its 11 numbers (K, b, offset flag, offset, radius, ...), as sent
 */
export async function readCalibration(link, options = {}) {
  if (!link || typeof link.write !== 'function' || !(link.lines instanceof LineQueue))
    throw new MagcalError('INVALID_ARGUMENT', 'readCalibration needs a link {write(bytes), lines: LineQueue}');
  const timeoutMs = options.timeoutMs ?? 2000;
  await link.write(new TextEncoder().encode(encodeGet()));
  const r = await nextMessage(link.lines, timeoutMs);
  if (!r) return { ok: false, empty: false, message: `no answer to GET within ${timeoutMs} ms` };
  if (!r.ok) return { ok: false, empty: false, message: `the answer to GET is unreadable: ${r.error}` };
  if (r.verb === 'NAK') {
    const code = r.fields[0] ?? '?';
    if (code === 'EMPTY') return { ok: true, empty: true, message: 'the device holds no calibration' };
    return { ok: false, empty: false, message: `the device refused GET: NAK ${code}, ${NAK_CODES[/** @type {keyof typeof NAK_CODES} */ (code)] ?? 'a code this host does not know'}` };
  }
  if (r.verb !== 'CAL') return { ok: false, empty: false, message: `unexpected answer to GET: ${r.line}` };
  const [id, crc, ...rest] = r.fields;
  return { ok: true, empty: false, id, crc, values: rest.map(Number), reply: r, message: `the device holds ${id} (${crc})` };
}
