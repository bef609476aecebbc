/**
 * Capture over the Web Serial API. A device that is unplugged or fails
 * mid-capture ends this capture with reason 'error'; the session keeps
 * every sample, and openSerialCapture() on a new port continues it.
 * @module magcal/capture/serial
 */
import { MagcalError } from '../errors.js';
import { StreamCapture } from './feed.js';

// Errors after which Web Serial hands out a fresh port.readable: the port
// is still there, only some bytes were lost.
const RECOVERABLE = new Set(['BufferOverrunError', 'BreakError', 'FramingError', 'ParityError']);

/** A capture from one open serial port; see StreamCapture for its events. */
export class SerialCapture extends StreamCapture {
  /**
   * @param {any} session @param {any} port a Web Serial SerialPort
   * @param {ConstructorParameters<typeof StreamCapture>[1]} options
   */
  constructor(session, port, options) {
    super(session, options);
    this.port = port;
    /** @type {any} */
    this.reader = null;
  }

  /** Reads until the port closes or fails; resolves to the close detail. */
  async run() {
    let error;
    while (this.port.readable && !this.closed && !this.closedByUser) {
      this.reader = this.port.readable.getReader();
      try {
        for (;;) {
          const { value, done } = await this.reader.read();
          if (done) break;
          if (value) this.push(value);
        }
        break;
      } catch (e) {
        if (this.closedByUser) break;
        const name = /** @type {any} */ (e)?.name;
        if (RECOVERABLE.has(name) && this.port.readable) {
          this.report(e);
          continue;
        }
        error = e;
        break;
      } finally {
        try { this.reader.releaseLock(); } catch { /* already released */ }
        this.reader = null;
      }
    }
    const result = this.finish(error !== undefined ? 'error' : 'closed', error);
    // A lost device cannot be closed cleanly; the port object is still freed.
    await this.port.close().catch(() => {});
    return result;
  }

  /** Stops reading and closes the port; resolves when it is closed. */
  async close() {
    this.closedByUser = true;
    if (this.reader) await this.reader.cancel().catch(() => {});
    return this.done;
  }
}

/**
 * Opens a Web Serial port and streams its text lines into a session.
 * Bytes before the first newline are dropped unless they are a header (a
 * port opened mid-stream starts inside a line); a header seen earlier in
 * the session is replayed so columns chosen by name still work.
 * @param {any} port a SerialPort (navigator.serial.requestPort())
 * @param {{session: any, baudRate?: number, serialOptions?: object,
 *   parser?: import('../../index.d.ts').StreamParserOptions, skipPartialFirstLine?: boolean, confirmColumns?: boolean}} options
 *   confirmColumns: hold a header-less stream of 3 or more columns until capture.useColumns() (StreamCapture)
 * @returns {Promise<SerialCapture>} capture; `capture.done` settles when it ends
 */
export async function openSerialCapture(port, options) {
  if (!port || typeof port.open !== 'function') throw new MagcalError('INVALID_ARGUMENT', 'openSerialCapture needs a SerialPort (navigator.serial.requestPort())');
  const o = options || /** @type {any} */ ({});
  if (!o.session) throw new MagcalError('INVALID_ARGUMENT', 'openSerialCapture needs options.session (a CaptureSession)');
  const baudRate = o.baudRate ?? 115200;
  if (!Number.isSafeInteger(baudRate) || baudRate <= 0) throw new MagcalError('INVALID_ARGUMENT', `baudRate must be a positive integer, got ${String(baudRate)}`);
  try {
    await port.open({ ...(o.serialOptions || {}), baudRate });
  } catch (e) {
    // Already open (a previous capture was not closed): reuse it.
    if (/** @type {any} */ (e)?.name !== 'InvalidStateError' || !port.readable) throw e;
  }
  const capture = new SerialCapture(o.session, port, {
    parser: o.parser, skipPartialFirstLine: o.skipPartialFirstLine ?? true, confirmColumns: o.confirmColumns === true,
  });
  capture.done = capture.run();
  return capture;
}
