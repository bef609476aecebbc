// Where samples come from: a Web Serial port, the core's simulator at
// 100 Hz (so the page works without hardware). Recorded files: importer.js.
import { openSerialCapture } from '../src/capture/index.js';
import { watchCapture } from './readout.js';
import { thrown, messageOf } from './text.js';

/** @typedef {import('./page.js').SourceForm} SourceForm */
/** @typedef {import('./session-internals').AppSession} AppSession */
/** @typedef {import('../capture.d.ts').SerialPortLike} SerialPortLike */
/**
 * The page's serial capture, with what the readout reads of it (readout.js), lent while the live check or Send to device has its port (capture-control.js).
 * @typedef {import('../capture.d.ts').SerialCapture & import('./readout.js').CaptureInternals & { lent?: boolean }} PageCapture
 */
/** The status line's report (status.js). @typedef {typeof import('./status.js').report} Report */

/**
 * Parser options from the form: blank = automatic, digits = column index, else a header name.
 * @param {SourceForm} form
 * @returns {import('../index.d.ts').StreamParserOptions}
 */
export function parserOptions(form) {
  const col = (/** @type {string} */ v) => (v.trim() === '' ? undefined : /^\d+$/.test(v.trim()) ? Number(v.trim()) : v.trim());
  const az = form.azcol.value.trim();
  // "none" (header-less streams): no azimuth column; explicit x and y keep the core from taking column 0.
  const o = { delimiter: form.delimiter.value, x: col(form.xcol.value), y: col(form.ycol.value), time: col(form.tcol.value), azimuth: az === 'none' ? undefined : col(az) };
  for (const k of /** @type {(keyof typeof o)[]} */ (Object.keys(o))) if (o[k] === undefined) delete o[k];
  return o;
}

/**
 * Connects to a serial port the user picks and streams it into the session.
 * `report(kind, text)` tells the page what happens; `given`: a port already
 * chosen (the one the live check or Send to device borrowed), to capture on again.
 * @param {AppSession} session @param {SourceForm} form @param {Report} report @param {SerialPortLike | null} [given]
 * @returns {Promise<PageCapture | null>}
 */
export async function connectSerial(session, form, report, given = null) {
  if (!('serial' in navigator)) {
    report('error', 'This browser has no Web Serial API (use Chromium or Chrome on http://127.0.0.1 or https).');
    return null;
  }
  let port = given;
  try {
    port ??= await /** @type {{ requestPort(): Promise<SerialPortLike> }} */ (navigator.serial).requestPort();
  } catch (e) {
    report('info', `No port chosen (${messageOf(e)}).`);
    return null;
  }
  const baudRate = Number(form.baud.value);
  // A stream without a header is held until its columns are confirmed (readout.js).
  const capture = /** @type {PageCapture} */ (await openSerialCapture(port, { session, baudRate, parser: parserOptions(form), confirmColumns: true }));
  report('ok', `Connected at ${baudRate} baud. Roll the carrier a full turn at the current azimuth.`);
  watchCapture(capture, baudRate);
  let rejected = 0;
  capture.addEventListener('rejected', (e) => {
    rejected = e.detail.rejected;
    const last = e.detail.lines.at(-1);
    report('rejects', `${rejected} unreadable line${rejected === 1 ? '' : 's'} skipped${last ? ` (last: line ${last.line}: ${last.message})` : ''}`);
  });
  capture.addEventListener('error', (e) => {
    if (thrown(e.detail.error).name !== 'NetworkError') report('warn', messageOf(e.detail.error));
  });
  capture.addEventListener('close', (e) => {
    const d = e.detail;
    if (d.reason === 'error')
      report('error', `The serial port was lost (${messageOf(d.error)}). All ${session.totalSamples} samples are kept: connect again to continue.`, 'disconnected');
    else if (capture.lent) report('info', `The port is lent to the live check or Send to device: not recording meanwhile (${d.samples} sample${d.samples === 1 ? '' : 's'} recorded from it so far); recording resumes when it is given back.`, 'lent');
    else if (d.heldBytes) report('warn', `Port closed before its columns were confirmed: ${Math.round(d.heldBytes / 1024)} KiB of lines were not recorded; ${d.samples} sample${d.samples === 1 ? '' : 's'} read from it.`, 'closed');
    else report('info', `Port closed; ${d.samples} sample${d.samples === 1 ? '' : 's'} read from it.`, 'closed');
  });
  return capture;
}

/**
 * Streams the core's simulator at 100 Hz: the set of the current azimuth
 * plays while the page is at that azimuth, as if a person rolled the
 * carrier there; pressing Next moves to the next set.
 * @param {import('../index.d.ts').Magcal} magcal @param {AppSession} session @param {Report} report
 */
export function startSimulator(magcal, session, report) {
  const sim = magcal.simulate({ seed: Date.now() % 1e9, azimuthsDeg: session.azimuthsDeg, turnsPerAzimuth: 1, samplesPerTurn: 360, sampleRateHz: 100 });
  const pos = new Map(sim.sets.map((s) => [s.azimuthDeg, 0]));
  const start = performance.now();
  let sent = 0;
  const tick = () => {
    const set = sim.sets.find((s) => s.azimuthDeg === session.currentAzimuthDeg);
    const due = Math.floor(((performance.now() - start) / 1000) * 100);
    const n = Math.max(0, due - sent);
    sent = due;
    if (!set || n === 0) return;
    const i = pos.get(set.azimuthDeg) ?? 0;
    const j = Math.min(set.x.length, i + n);
    if (j > i) {
      session.addSamples({ x: set.x.subarray(i, j), y: set.y.subarray(i, j), t: set.t.subarray(i, j) });
      pos.set(set.azimuthDeg, j);
      if (j === set.x.length) report('turn', `Simulated turn at ${set.azimuthDeg}° complete: press N for the next azimuth.`);
    }
  };
  const timer = setInterval(tick, 20);
  report('ok', 'Simulating a rolling magnetometer at 100 Hz (seeded core simulator).');
  return {
    stop: () => clearInterval(timer),
    truth: sim.truth,
    /** Plays an azimuth's turn again from its start (after Redo or an undone Redo). */
    restart: (/** @type {number} */ az) => pos.has(az) && pos.set(az, 0),
  };
}
