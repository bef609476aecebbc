/**
 * Real serial ports in Node, over the `serialport` npm package (an optional
 * peer dependency, imported only when a port is opened). The bytes go
 * through the same StreamCapture as Web Serial's openSerialCapture(): the
 * baud rate and line settings are applied to the port, a disconnect ends
 * the capture with reason 'error' and keeps every complete line, the line
 * cut by the disconnect is dropped, and a new capture on the same session
 * (openSerialPortCapture() again, or captureSerialPort() which reopens the
 * port by itself) drops the partial first line and replays the header.
 * @module magcal/capture/serialport
 */
import { MagcalError } from '../errors.js';
import { StreamCapture } from './feed.js';

const bad = (/** @type {string} */ m) => { throw new MagcalError('INVALID_ARGUMENT', m); };

/** @type {Promise<any> | null} */
let loaded = null;

/**
 * The `serialport` package's SerialPort class, imported on first use;
 * INVALID_ARGUMENT saying how to install it when it is not installed.
 * @param {string} [specifier] the module to import (tests give a missing one)
 * @returns {Promise<any>}
 */
export async function loadSerialPort(specifier = 'serialport') {
  const load = () => import(specifier).then((mod) => mod.SerialPort || mod.default?.SerialPort, (e) => {
    const code = /** @type {any} */ (e)?.code;
    if (code === 'ERR_MODULE_NOT_FOUND' || code === 'MODULE_NOT_FOUND')
      throw new MagcalError('INVALID_ARGUMENT',
        `serial ports in Node need the '${specifier}' package (an optional peer dependency of magcal, not installed): npm install ${specifier}`, { cause: e });
    throw e;
  });
  if (specifier !== 'serialport') return load();
  if (!loaded) loaded = load().catch((e) => { loaded = null; throw e; });
  return loaded;
}

/**
 * Web Serial's SerialOptions names (and serialport's own) -> serialport's
 * constructor options, checked.
 * @param {any} o
 */
export function serialPortOptions(o) {
  const baudRate = o.baudRate ?? 115200;
  if (!Number.isSafeInteger(baudRate) || baudRate <= 0) bad(`baudRate must be a positive integer, got ${String(baudRate)}`);
  const so = { ...(o.serialOptions || {}) };
  /** @type {Record<string, unknown>} */
  const out = { baudRate, dataBits: 8, stopBits: 1, parity: 'none', rtscts: false };
  if (so.dataBits !== undefined) {
    if (![5, 6, 7, 8].includes(so.dataBits)) bad(`serialOptions.dataBits must be 5, 6, 7 or 8, got ${String(so.dataBits)}`);
    out.dataBits = so.dataBits;
  }
  if (so.stopBits !== undefined) {
    if (![1, 1.5, 2].includes(so.stopBits)) bad(`serialOptions.stopBits must be 1, 1.5 or 2, got ${String(so.stopBits)}`);
    out.stopBits = so.stopBits;
  }
  if (so.parity !== undefined) {
    if (!['none', 'even', 'odd', 'mark', 'space'].includes(so.parity)) bad(`serialOptions.parity must be none, even, odd, mark or space, got ${String(so.parity)}`);
    out.parity = so.parity;
  }
  if (so.flowControl !== undefined) {
    if (so.flowControl !== 'none' && so.flowControl !== 'hardware') bad(`serialOptions.flowControl must be 'none' or 'hardware', got ${String(so.flowControl)}`);
    out.rtscts = so.flowControl === 'hardware';
  }
  // serialport's own names pass through (rtscts, xon, xoff, hupcl, lock, ...).
  for (const [k, v] of Object.entries(so)) if (!['dataBits', 'stopBits', 'parity', 'flowControl', 'bufferSize'].includes(k)) out[k] = v;
  if (so.bufferSize !== undefined) out.highWaterMark = so.bufferSize;
  return out;
}

/** A capture from one open serialport port; see StreamCapture for its events. */
export class SerialPortCapture extends StreamCapture {
  /**
   * @param {any} session @param {any} port a serialport SerialPort (not open yet)
   * @param {ConstructorParameters<typeof StreamCapture>[1]} options
   */
  constructor(session, port, options) {
    super(session, options);
    this.port = port;
    this.path = port.path;
    /** @type {(detail: any) => void} */
    let settle = () => {};
    this.done = new Promise((r) => { settle = r; });
    this.settle = settle;
    port.on('data', (/** @type {Buffer} */ chunk) => this.push(new Uint8Array(chunk.buffer, chunk.byteOffset, chunk.byteLength)));
    port.on('error', (/** @type {unknown} */ e) => {
      // Errors after open (a failed read); the 'close' that follows ends it.
      if (!this.closed) this.report(e);
    });
    port.on('close', (/** @type {any} */ err) => {
      // serialport passes a DisconnectedError when the device went away.
      if (this.closedByUser && !err) this.settle(this.finish('closed'));
      else this.settle(this.finish('error', err || new MagcalError('INVALID_ARGUMENT', `${this.path}: the port closed`)));
    });
    this.cancel = () => {
      if (port.isOpen) port.close(() => {});
      else this.settle(this.finish('closed'));
    };
  }

  /** Stops reading and closes the port; resolves to the close detail. */
  async close() {
    this.closedByUser = true;
    this.cancel();
    return this.done;
  }
}

/**
 * Opens a serial port with the `serialport` package and streams its text
 * lines into a session, exactly as openSerialCapture() does for a Web
 * Serial port. Rejects when the port cannot be opened (no such device,
 * in use, permissions); the session is unchanged then.
 * @param {string} path device path (/dev/ttyUSB0, /dev/ttyACM0, COM3, a pty)
 * @param {{session: any, baudRate?: number, serialOptions?: object, parser?: import('../../index.d.ts').StreamParserOptions,
 *   skipPartialFirstLine?: boolean, SerialPort?: any}} options
 *   serialOptions: Web Serial names (dataBits, stopBits, parity, flowControl, bufferSize)
 *   or serialport's (rtscts, xon, xoff, hupcl, lock); SerialPort: a class to use
 *   instead of the package's (e.g. its SerialPortMock)
 * @returns {Promise<SerialPortCapture>} `capture.done` settles when it ends
 */
export async function openSerialPortCapture(path, options) {
  if (typeof path !== 'string' || path === '') bad('openSerialPortCapture needs a device path (e.g. /dev/ttyUSB0, COM3)');
  const o = options || /** @type {any} */ ({});
  if (!o.session) bad('openSerialPortCapture needs options.session (a CaptureSession)');
  const settings = serialPortOptions(o);
  const SerialPort = o.SerialPort || (await loadSerialPort());
  const port = new SerialPort({ ...settings, path, autoOpen: false });
  await new Promise((resolve, reject) => port.open((/** @type {any} */ e) => (e ? reject(e) : resolve(undefined))));
  const capture = new SerialPortCapture(o.session, port, { parser: o.parser, skipPartialFirstLine: o.skipPartialFirstLine ?? true });
  capture.settings = settings;
  return capture;
}

const sleep = (/** @type {number} */ ms) => new Promise((r) => setTimeout(r, ms));

/**
 * A port kept open across disconnects: whenever the device goes away (USB
 * unplugged, adapter reset), the port is reopened as soon as it is back and
 * the capture continues in the same session. Events: 'open' {capture,
 * connection}, 'disconnect' {result, connection} (result as StreamCapture's
 * 'close'), 'retry' {error, attempts} while the port cannot be opened, and
 * every capture's 'data', 'rejected' and 'error' re-dispatched.
 */
export class SerialPortLink extends EventTarget {
  /**
   * @param {string} path
   * @param {Parameters<typeof openSerialPortCapture>[1] & {reconnect?: boolean, retryMs?: number}} options
   */
  constructor(path, options) {
    super();
    this.path = path;
    this.options = options;
    this.retryMs = options.retryMs ?? 250;
    if (!(this.retryMs > 0)) bad(`retryMs must be > 0, got ${String(options.retryMs)}`);
    this.reconnect = options.reconnect !== false;
    /** @type {SerialPortCapture | null} */
    this.capture = null;
    this.connections = 0;
    this.stopped = false;
    this.samples = 0;
    /** @type {() => void} */
    this.wake = () => {};
    /** Settles when stop() is called or, without reconnect, the port is lost: {reason, connections, samples}. */
    this.done = this.run();
  }

  /** @param {string} type @param {object} detail */
  emit(type, detail) {
    this.dispatchEvent(new CustomEvent(type, { detail }));
  }

  async run() {
    let attempts = 0;
    let last = /** @type {any} */ (null);
    while (!this.stopped) {
      let capture;
      try {
        capture = await openSerialPortCapture(this.path, this.options);
      } catch (e) {
        if (this.stopped) break;
        // The first open must work: a wrong path is a mistake, not a disconnect.
        if (this.connections === 0 || !this.reconnect) throw e;
        attempts++;
        this.emit('retry', { error: e, attempts });
        await new Promise((r) => {
          this.wake = () => r(undefined);
          setTimeout(r, this.retryMs);
        });
        continue;
      }
      attempts = 0;
      this.connections++;
      if (this.stopped) {
        await capture.close();
        break;
      }
      this.capture = capture;
      for (const type of ['data', 'rejected', 'error'])
        capture.addEventListener(type, (ev) => this.emit(type, /** @type {CustomEvent} */ (ev).detail));
      this.emit('open', { capture, connection: this.connections });
      last = await capture.done;
      this.samples += last.samples;
      this.capture = null;
      if (this.stopped) break;
      this.emit('disconnect', { result: last, connection: this.connections });
      if (!this.reconnect) break;
      // A device that vanished takes a moment to come back.
      await sleep(Math.min(this.retryMs, 50));
    }
    return { reason: this.stopped ? 'closed' : 'error', connections: this.connections, samples: this.samples, last };
  }

  /** Closes the port (if open) and stops reconnecting; resolves like `done`. */
  async stop() {
    this.stopped = true;
    this.wake();
    if (this.capture) await this.capture.close();
    return this.done;
  }
}

/**
 * Opens `path` and keeps capturing into `options.session` across
 * disconnects (reconnect: false stops at the first one). Rejects if the
 * first open fails; later failures are retried every `retryMs` (250).
 * @param {string} path
 * @param {ConstructorParameters<typeof SerialPortLink>[1]} options
 * @returns {Promise<SerialPortLink>} once the port is open
 */
export async function captureSerialPort(path, options) {
  if (typeof path !== 'string' || path === '') bad('captureSerialPort needs a device path (e.g. /dev/ttyUSB0, COM3)');
  if (!options || !options.session) bad('captureSerialPort needs options.session (a CaptureSession)');
  const link = new SerialPortLink(path, options);
  await new Promise((resolve, reject) => {
    link.addEventListener('open', resolve, { once: true });
    link.done.then(resolve, reject);
  });
  return link;
}
