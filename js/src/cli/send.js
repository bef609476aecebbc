/**
 * magcal send: writes a calibration to a device over a serial port (the
 * `serialport` package, an optional peer dependency) with the magcal line
 * protocol (ACK/NAK and read-back) or MotionCal's packet; see
 * docs/device-protocol.md and ../device/.
 * @module magcal/cli/send
 */
import { parseArgs } from 'node:util';
import { UsageError, toInt } from './args.js';
import { CliError } from './input.js';
import { readCalibration } from './verify.js';
import { sendCalibration, LineQueue, encodeSet, encodeMotionCal, ID_PATTERN } from '../device/index.js';
import { loadSerialPort, serialPortOptions } from '../capture/serialport.js';

export const usage = `usage: magcal send --port PATH --calibration FILE.json [options]
Writes the calibration to the device on PATH and checks its answer: with the
magcal encoding the device acknowledges (ACK) or refuses (NAK, with a reason)
and the stored calibration is read back and compared (docs/device-protocol.md).
Exit status 0 only when the device stored it and read it back equal.
  --port PATH              serial device (/dev/ttyUSB0, /dev/ttyACM0, COM3)
  --calibration FILE.json  calibration (magcal calibrate --out) or a saved session
  --baud N                 baud rate (default 115200)
  --id ID                  calibration id, 1-32 of A-Z a-z 0-9 . _ - (default: the
                           calibration's own, CRC-32 of its numbers)
  --encoding magcal|motioncal   magcal (default) or MotionCal's 68-byte packet
                           (as Adafruit_Sensor_Calibration reads it; no answer)
  --timeout MS             wait for each answer (default 2000)
  --no-read-back           stop at the ACK
  --dry-run                print what would be sent (no port is opened)
`;

const options = {
  port: { type: 'string' }, calibration: { type: 'string' }, baud: { type: 'string' }, id: { type: 'string' },
  encoding: { type: 'string' }, timeout: { type: 'string' }, 'no-read-back': { type: 'boolean' }, 'dry-run': { type: 'boolean' },
  help: { type: 'boolean', short: 'h' },
};

/**
 * Opens a serialport port and runs `fn(link)`; the port is closed after.
 * @param {string} path @param {number} baudRate @param {(link: any) => Promise<any>} fn @param {any} [SerialPort]
 */
export async function withSerialPortLink(path, baudRate, fn, SerialPort) {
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
  let parsed;
  try {
    parsed = parseArgs({ args: argv, options: /** @type {any} */ (options), strict: true, allowPositionals: false });
  } catch (e) {
    throw new UsageError(/** @type {Error} */ (e).message.replace(/\. To specify a positional.*$/s, ''));
  }
  const v = /** @type {Record<string, any>} */ (parsed.values);
  if (v.help) return process.stdout.write(usage), 0;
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
