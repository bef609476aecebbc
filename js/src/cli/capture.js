/**
 * magcal capture: a serial port -> a capture session, azimuth by azimuth,
 * saved as a "magcal.session" document (magcal calibrate reads it back).
 * For people at a terminal (a live line per azimuth, Enter for the next
 * one) and for rig scripts (--azimuth-column: the rig prints its azimuth;
 * --progress json: one JSON object per line per event on stdout).
 * @module magcal/cli/capture
 */
import { closeSync, openSync, readFileSync, readSync, renameSync, writeFileSync } from 'node:fs';
import { beginCommand, optionValues } from './definition.js';
import { CaptureSession, DEFAULT_AZIMUTHS } from '../capture/session.js';
import { captureSerialPort } from '../capture/serialport.js';
import { calibrationToJSON } from '../json.js';
import { UsageError, toColumn, toDelimiter, toDouble, toDoubles, toInt } from './args.js';
import { CliError } from './errors.js';
import { runWasmCli } from './wasm-cli.js';

const BAR = 24;
/** A coverage bar: one cell per 15 degrees covered. @param {number} deg */
const bar = (deg) => {
  const n = Math.max(0, Math.min(BAR, Math.round((deg / 360) * BAR)));
  return '#'.repeat(n) + '-'.repeat(BAR - n);
};

/** @param {string[]} argv @param {() => Promise<any>} load */
export async function runCapture(argv, load) {
  const a = beginCommand('capture', argv);
  if (!a) return 0;
  const v = optionValues(a);
  if (v.port === undefined) throw new UsageError('option --port PATH is required');
  if (v.out === undefined) throw new UsageError('option --out FILE.json is required');
  if (v.azimuths !== undefined && v['azimuth-column'] !== undefined) throw new UsageError('give --azimuths or --azimuth-column, not both');
  if (v.progress !== undefined && v.progress !== 'json') throw new UsageError(`option --progress: '${v.progress}' is not json`);
  if (v['calibration-out'] !== undefined && !v.calibrate) throw new UsageError('--calibration-out needs --calibrate');
  const baudRate = v.baud === undefined ? 115200 : toInt('baud', v.baud, 1, 100_000_000);
  const columnMode = v['azimuth-column'] !== undefined;
  const azimuths = v.azimuths === undefined ? [...DEFAULT_AZIMUTHS] : toDoubles('azimuths', v.azimuths, 1, 1000);
  if (new Set(azimuths).size !== azimuths.length) throw new UsageError(`option --azimuths: ${v.azimuths} has duplicates`);
  const idleS = v.idle === undefined ? 0 : toDouble('idle', v.idle);
  if (v.idle !== undefined && !(idleS > 0)) throw new UsageError(`option --idle: ${v.idle} must be > 0`);
  /** @type {Record<string, string | number>} */
  const parser = {};
  if (v.x !== undefined) parser.x = toColumn(v.x);
  if (v.y !== undefined) parser.y = toColumn(v.y);
  if (columnMode) parser.azimuth = toColumn(/** @type {string} */ (v['azimuth-column']));
  if (v.delimiter !== undefined) parser.delimiter = toDelimiter(v.delimiter);

  const json = v.progress === 'json';
  const tty = !json && !!process.stderr.isTTY;
  const m = await load();
  // Column mode: azimuths come from the data (the first one replaces the placeholder 0).
  const session = new CaptureSession(m, { azimuthsDeg: columnMode ? [] : azimuths });
  const out = /** @type {string} */ (v.out);

  /** @param {string} event @param {object} [detail] */
  const emit = (event, detail = {}) => {
    if (json) process.stdout.write(`${JSON.stringify({ event, t: Date.now() / 1000, ...detail })}\n`);
  };
  let live = false;
  /** Text display on stderr: a live line on a terminal, plain lines otherwise. @param {string} line */
  const say = (line) => {
    if (json) return;
    if (live) process.stderr.write('\r\x1b[K');
    live = false;
    process.stderr.write(`${line}\n`);
  };
  /** @param {any} c coverage */
  const statusLine = (c) => `${String(c.azimuthDeg).padStart(6)}°  [${bar(c.coveredDeg)}] ${c.coveredDeg.toFixed(0).padStart(3)}° covered, gap ${c.largestGapDeg.toFixed(0).padStart(3)}°, ${c.turns} turn${c.turns === 1 ? '' : 's'}, ${c.samples} samples`;
  const showLive = (/** @type {any} */ c) => {
    if (!tty) return;
    process.stderr.write(`\r\x1b[K${statusLine(c)}`);
    live = true;
  };

  let current = columnMode ? NaN : session.currentAzimuthDeg;
  let promptedTurn = false;
  const index = () => session.azimuthsDeg.indexOf(current);
  const announce = (/** @type {string} */ how) => {
    promptedTurn = false;
    emit('azimuth', { azimuthDeg: current, index: index(), of: columnMode ? null : session.azimuthsDeg.length, how });
    if (columnMode) say(`azimuth ${current}° (from the rig's ${v['azimuth-column']} column)`);
    else say(`azimuth ${current}° (${index() + 1} of ${session.azimuthsDeg.length}): roll the carrier at least one full turn, then press Enter`);
  };

  // Saving: atomically (a Ctrl-C during a write leaves the previous file).
  let savedSamples = -1;
  const save = (/** @type {string} */ why) => {
    const text = JSON.stringify(session);
    try {
      writeFileSync(`${out}.tmp`, text);
      renameSync(`${out}.tmp`, out);
    } catch (e) {
      throw new CliError(`${out}: cannot write: ${/** @type {Error} */ (e).message}`);
    }
    savedSamples = session.totalSamples;
    emit('saved', { path: out, samples: session.totalSamples, azimuths: session.azimuthsDeg.length, why });
  };

  session.addEventListener('coverage', (e) => {
    const c = /** @type {any} */ (e).detail;
    emit('coverage', {
      azimuthDeg: c.azimuthDeg, samples: c.samples, coveredDeg: c.coveredDeg, largestGapDeg: c.largestGapDeg, turns: c.turns,
    });
    if (c.azimuthDeg === current) showLive(c);
  });
  session.addEventListener('turn', (e) => {
    const d = /** @type {any} */ (e).detail;
    emit('turn', d);
    if (!tty) say(`  ${d.azimuthDeg}°: ${d.turns} complete turn${d.turns === 1 ? '' : 's'}`);
    if (!columnMode && d.azimuthDeg === current && !promptedTurn) {
      promptedTurn = true;
      const i = index();
      const next = i + 1 < session.azimuthsDeg.length ? `Enter: next azimuth (${session.azimuthsDeg[i + 1]}°)` : 'Enter: finish';
      emit('prompt', { azimuthDeg: current, message: next });
      if (tty) say(`  turn complete at ${current}°; ${next}`);
    }
  });

  let link;
  try {
    link = await captureSerialPort(/** @type {string} */ (v.port), { session, baudRate, parser, reconnect: !v['no-reconnect'] });
  } catch (e) {
    const err = /** @type {any} */ (e);
    session.close();
    throw new CliError(`${v.port}: cannot open: ${err.message}${err.code && !String(err.message).includes(err.code) ? ` (${err.code})` : ''}`);
  }
  emit('open', { port: v.port, baudRate, connection: 1 });
  say(`magcal capture: ${v.port} open at ${baudRate} baud; Ctrl-C saves and ends`);
  if (!columnMode) announce('start');

  let lastData = 0;
  /** @type {(reason: string) => void} */
  let finish = () => {};
  const ended = new Promise((resolve) => { finish = resolve; });
  /** Samples per azimuth after the last chunk: in column mode the rig moved on when another azimuth grows. */
  const counts = new Map();
  link.addEventListener('data', () => {
    lastData = Date.now();
    if (!columnMode) return;
    let moved = NaN;
    for (const a of session.azimuthsDeg) {
      const n = session.sets.get(a).count;
      if (n > (counts.get(a) ?? 0) && a !== current) moved = a;
      counts.set(a, n);
    }
    if (Number.isNaN(moved)) return;
    if (live) process.stderr.write('\n'), (live = false);
    const first = Number.isNaN(current);
    current = moved;
    if (!first) save('azimuth');
    announce('column');
    session.flushCoverage();
  });
  link.addEventListener('rejected', (e) => {
    for (const r of /** @type {any} */ (e).detail.lines) {
      emit('rejected', { line: r.line, code: r.code, message: r.message });
      say(`magcal capture: ${v.port}: line ${r.line}: ${r.message} (${r.code})`);
    }
  });
  link.addEventListener('error', (e) => {
    const err = /** @type {any} */ (e).detail.error;
    if (err && err.disconnected) return; // reported as a disconnect
    emit('error', { message: String(err?.message ?? err), code: err?.code ?? null });
  });
  link.addEventListener('disconnect', (e) => {
    const d = /** @type {any} */ (e).detail;
    emit('disconnect', { reason: d.result.reason, message: String(d.result.error?.message ?? ''), samples: session.totalSamples });
    say(`magcal capture: ${v.port} lost (${d.result.error?.message ?? d.result.reason}); ${v['no-reconnect'] ? 'ending' : 'waiting for it to come back'} (${session.totalSamples} samples kept)`);
    save('disconnect');
  });
  link.addEventListener('open', (e) => {
    const d = /** @type {any} */ (e).detail;
    emit('open', { port: v.port, baudRate, connection: d.connection });
    say(`magcal capture: ${v.port} open again (connection ${d.connection})`);
  });
  link.done.then(() => finish('port-closed'), () => finish('port-closed'));

  // Enter and commands on stdin (a rig script may write them too).
  const onLine = (/** @type {string} */ raw) => {
    const cmd = raw.trim().toLowerCase();
    if (cmd === 'q' || cmd === 'quit' || cmd === 'stop') return finish('stopped');
    if (columnMode) return;
    session.flushCoverage();
    if (cmd === '' || cmd === 'n' || cmd === 'next') {
      if (index() + 1 >= session.azimuthsDeg.length) return finish('complete');
      current = session.nextAzimuth();
    } else if (cmd === 'b' || cmd === 'back') {
      current = session.previousAzimuth();
    } else if (cmd === 'r' || cmd === 'redo') {
      current = session.redo(current);
    } else return say(`magcal capture: '${raw.trim()}': Enter = next azimuth, r = redo, b = back, q = finish`);
    if (live) process.stderr.write('\n'), (live = false);
    save('azimuth');
    announce(cmd === '' ? 'enter' : cmd);
  };
  let pending = '';
  const onStdin = (/** @type {Buffer} */ chunk) => {
    pending += chunk.toString('utf8');
    let nl;
    while ((nl = pending.indexOf('\n')) >= 0) {
      const line = pending.slice(0, nl);
      pending = pending.slice(nl + 1);
      onLine(line);
    }
  };
  const stdinOn = !process.stdin.destroyed;
  if (stdinOn) {
    process.stdin.on('data', onStdin);
    process.stdin.on('error', () => {});
  }

  // A status line per 250 ms while samples come, for rig scripts.
  let shown = -1;
  const timer = setInterval(() => {
    const n = session.totalSamples;
    if (n !== shown) {
      shown = n;
      // Coverage is throttled per batch: bring it up to date once the data
      // pauses, so a turn completed by the last samples is reported.
      session.flushCoverage();
      emit('status', { azimuthDeg: Number.isNaN(current) ? null : current, samples: n, connected: link.capture !== null });
    }
    if (idleS > 0 && lastData > 0 && Date.now() - lastData > idleS * 1000) finish('idle');
  }, 250);
  let interrupts = 0;
  const onSigint = () => {
    if (++interrupts > 1) process.exit(130);
    finish('interrupted');
  };
  process.on('SIGINT', onSigint);

  const reason = await ended;
  clearInterval(timer);
  await link.stop();
  session.flushCoverage();
  if (stdinOn) {
    process.stdin.off('data', onStdin);
    process.stdin.destroy();
  }
  if (live) process.stderr.write('\n'), (live = false);
  // Azimuths without a sample (the column mode's placeholder, a list not finished) are not saved.
  for (const a of [...session.azimuthsDeg]) if (session.samples(a).x.length === 0 && session.azimuthsDeg.length > 1) session.removeAzimuth(a);
  save('end');
  const summary = session.coverage().map((c) => ({ azimuthDeg: c.azimuthDeg, samples: c.samples, turns: c.turns, coveredDeg: c.coveredDeg }));
  say(`magcal capture: ${reason}; ${session.totalSamples} samples in ${session.azimuthsDeg.length} azimuths saved to ${out}`);
  for (const c of session.coverage()) say(statusLine(c));
  let status = 0;
  if (v.calibrate) {
    try {
      const cal = session.calibrate();
      save('calibrated');
      const doc = calibrationToJSON(cal);
      if (v['calibration-out'] !== undefined) {
        try {
          writeFileSync(v['calibration-out'], doc);
        } catch (e) {
          throw new CliError(`${v['calibration-out']}: cannot write: ${/** @type {Error} */ (e).message}`);
        }
      }
      emit('calibrated', { K: cal.K, b: cal.b, predictedRollRmsDeg: cal.report.predictedRollRmsDeg, quality: cal.report.quality.grade });
      // The report is the one magcal calibrate prints for the saved session:
      // the C++ CLI's, on the same sets (the core's title and text).
      if (!json) status = await runWasmCli(['calibrate', out], [{ path: out, sets: session.selectedSets() }]);
    } catch (e) {
      if (e instanceof CliError) throw e;
      const err = /** @type {any} */ (e);
      emit('error', { message: err.message, code: err.code ?? null });
      say(`magcal capture: cannot calibrate: ${err.message} (${err.code}); the samples are saved in ${out}`);
      status = 1;
    }
  }
  emit('end', { reason, samples: session.totalSamples, saved: savedSamples === session.totalSamples, azimuths: summary });
  process.off('SIGINT', onSigint);
  session.close();
  return status;
}

/**
 * A saved session for magcal calibrate: null when `path` is not one (stdin,
 * or a file that does not start with '{'), else its selected samples per
 * azimuth and input statistics for the report.
 * @param {string} path @param {import('../../index.d.ts').Magcal} m
 */
export function readSessionFile(path, m) {
  if (path === '-') return null;
  let head = '';
  try {
    const fd = openSync(path, 'r');
    const buf = Buffer.alloc(256);
    const n = readSync(fd, buf, 0, buf.length, 0);
    closeSync(fd);
    head = buf.subarray(0, n).toString('utf8').replace(/^\uFEFF/, '').trimStart();
  } catch {
    return null; // readSamples reports what is wrong with the file
  }
  if (!head.startsWith('{')) return null;
  let session;
  try {
    session = CaptureSession.fromJSON(m, readFileSync(path, 'utf8'));
  } catch (e) {
    const err = /** @type {any} */ (e);
    throw new CliError(`${path}: not a magcal.session document: ${err.message}${err.code ? ` (${err.code})` : ''}`);
  }
  try {
    const sets = session.selectedSets();
    const samples = session.totalSamples;
    return { sets, stats: { lines: samples, samples, rejected: 0, hasAzimuth: true } };
  } catch (e) {
    const err = /** @type {any} */ (e);
    throw new CliError(`${path}: ${err.message} (${err.code})`);
  } finally {
    session.close();
  }
}
