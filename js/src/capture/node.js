/**
 * Node adapters for capture sessions: real serial ports (./serialport.js,
 * over the optional `serialport` package), any Readable (a file, a TCP
 * socket, a serial device opened as a file) and recorded CSV files replayed
 * in real time. Also re-exports everything of ./index.js.
 * @module magcal/capture/node
 */
import { readFile } from 'node:fs/promises';
import { StreamCapture, pump } from './feed.js';
import { replayCsv } from './replay.js';

export * from './index.js';
export { openSerialPortCapture, captureSerialPort, SerialPortCapture, SerialPortLink } from './serialport.js';

/**
 * Reads a Node readable stream into a session until it ends (a last line
 * without a newline is parsed) or fails (samples so far are kept, the
 * partial line is dropped, 'error' and 'close' {reason: 'error'} fire).
 * @param {NodeJS.ReadableStream | AsyncIterable<Uint8Array | string>} readable
 * @param {any} session CaptureSession
 * @param {{parser?: import('../../index.d.ts').StreamParserOptions, skipPartialFirstLine?: boolean}} [options]
 *   skipPartialFirstLine: true for a device opened mid-stream (default false)
 * @returns {StreamCapture} `capture.done` settles when it ends; close() stops it
 */
export function captureFromStream(readable, session, options = {}) {
  const capture = new StreamCapture(session, { parser: options.parser, skipPartialFirstLine: options.skipPartialFirstLine ?? false });
  const r = /** @type {any} */ (readable);
  // destroy() ends the for-await loop; the reason is then 'closed'.
  capture.cancel = () => { if (typeof r.destroy === 'function') r.destroy(); };
  capture.done = pump(capture, readable, { flushAtEnd: true });
  return capture;
}

/**
 * Replays a recorded CSV file at its recorded rate (time column) or at
 * `rateHz`, into the session.
 * @param {string | URL} path
 * @param {any} session CaptureSession
 * @param {Parameters<typeof replayCsv>[2]} [options]
 */
export async function replayCsvFile(path, session, options) {
  return replayCsv(await readFile(path), session, options);
}
