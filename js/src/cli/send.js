/**
 * magcal send: writes a calibration to a device over a serial port (the
 * `serialport` package, an optional peer dependency) with the magcal line
 * protocol (ACK/NAK and read-back) or MotionCal's packet; see
 * docs/device-protocol.md and ../device/.
 * @module magcal/cli/send
 */
import { readFileSync } from 'node:fs';
import { UsageError, toInt } from './args.js';
import { beginCommand, optionValues } from './definition.js';
import { CliError } from './errors.js';
import { calibrationFromJSON } from '../json.js';
import { sendCalibration, LineQueue, encodeSet, encodeMotionCal, ID_PATTERN } from '../device/index.js';
import { loadSerialPort, serialPortOptions } from '../capture/serialport.js';

/**
 * Opens a serialport port and runs `fn(link)`; the port is closed after.
 * @param {string} path @param {number} baudRate @param {(link: any) => Promise<any>} fn @param {any} [SerialPort]
 */
async function withSerialPortLink(path, baudRate, fn, SerialPort) {
  const SP = SerialPort ?? (await loadSerialPort());
  const port = new SP({ ...serialPortOptions({ baudRate }), path, autoOpen: false });
  await new Promise((ok, fail) => port.open((/** @type {any} */ e) => (e ? fail(e) : ok(undefined))));
  const lines = new LineQueue();
  port.on('data', (/** @type {Buffer} */ d) => lines.push(new Uint8Array(d.buffer, d.byteOffset, d.byteLength)));
  const write = (/** @type {Uint8Array} */ b) => new Promise((ok, fail) => port.write(Buffer.from(b), (/** @type {any} */ e) => (e ? fail(e) : port.drain(() => ok(undefined)))));
  try {
    return await fn({ write, lines });
  } finally {
    await new Promise((r) => (port.isOpen ? port.close(() => r(undefined)) : r(undefined)));
  }
}

/** @param {string[]} argv */
export async function runSend(argv) {
  // Options and usage: cli/commands.json.
  const a = beginCommand('send', argv);
  if (!a) return 0;
  const v = optionValues(a);
  if (v.calibration === undefined) throw new UsageError('option --calibration FILE.json is required');
  if (v.port === undefined && !v['dry-run']) throw new UsageError('option --port PATH is required');
  const encoding = v.encoding ?? 'magcal';
  if (encoding !== 'magcal' && encoding !== 'motioncal') throw new UsageError(`option --encoding: '${encoding}' is not magcal or motioncal`);
  if (v.id !== undefined && !ID_PATTERN.test(v.id)) throw new UsageError(`option --id: '${v.id}' is not 1 to 32 of A-Z a-z 0-9 . _ -`);
  if (v.id !== undefined && encoding === 'motioncal') throw new UsageError('option --id: the MotionCal packet has no calibration id');
  const baud = v.baud === undefined ? 115200 : toInt('baud', v.baud, 1, 1e8);
  const timeoutMs = v.timeout === undefined ? 2000 : toInt('timeout', v.timeout, 1, 600_000);
  const cal = readCalibration(v.calibration);
  let preview;
  try {
    preview = encoding === 'motioncal' ? encodeMotionCal(cal) : encodeSet(cal, { id: v.id });
  } catch (e) {
    throw new CliError(`${v.calibration}: ${/** @type {Error} */ (e).message}`);
  }
  if (v['dry-run']) {
    if ('line' in preview) process.stdout.write(preview.line);
    else process.stdout.write(`${Buffer.from(preview.bytes).toString('hex')}\n`);
    return 0;
  }
  let r;
  try {
    r = await withSerialPortLink(v.port, baud, (link) => sendCalibration(link, cal, { id: v.id, encoding, timeoutMs, readBack: !v['no-read-back'] }));
  } catch (e) {
    const err = /** @type {any} */ (e);
    if (err?.name === 'MagcalError') throw e;
    throw new CliError(`${v.port}: cannot open or write: ${err?.message ?? err}`);
  }
  if (r.ok) {
    process.stdout.write(`magcal send: ${v.port}: ${r.message}\n`);
    return 0;
  }
  process.stderr.write(`magcal send: ${v.port}: ${r.message} (${r.code})\n`);
  return 1;
}

/** Reads a calibration document, or the calibration inside a saved session. @param {string} path */
function readCalibration(path) {
  let text;
  try {
    text = readFileSync(path === '-' ? 0 : path, 'utf8');
  } catch (e) {
    throw new CliError(`${path}: cannot open: ${/** @type {Error} */ (e).message}`);
  }
  try {
    let doc;
    try {
      doc = JSON.parse(text);
    } catch {
      return calibrationFromJSON(text); // its PARSE_ERROR message
    }
    if (doc && doc.schema === 'magcal.session') {
      if (!doc.calibration) throw new CliError(`${path}: the session holds no calibration (run magcal capture with --calibrate, or magcal calibrate ${path} --out FILE.json)`);
      return calibrationFromJSON(doc.calibration);
    }
    return calibrationFromJSON(doc);
  } catch (e) {
    if (e instanceof CliError) throw e;
    const err = /** @type {any} */ (e);
    throw new CliError(`${path}: ${err.message} (${err.code})`);
  }
}
