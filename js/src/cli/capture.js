/**
 * magcal capture: a serial port -> a capture session, azimuth by azimuth,
 * saved as a "magcal.session" document (magcal calibrate reads it back).
 * For people at a terminal (a live line per azimuth, Enter for the next
 * one) and for rig scripts (--azimuth-column: the rig prints its azimuth;
 * --progress json: one JSON object per line per event on stdout).
 * @module magcal/cli/capture
 */
import { renameSync, writeFileSync } from 'node:fs';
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

/**
 * The command's options, checked (UsageError naming the option).
 * @param {Record<string, any>} v optionValues() of the command line
 */
function captureOptions(v) {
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
  return {
    port: /** @type {string} */ (v.port), out: /** @type {string} */ (v.out), baudRate, columnMode, azimuthColumn: v['azimuth-column'],
    azimuths, idleS, parser, json, tty: !json && !!process.stderr.isTTY, reconnect: !v['no-reconnect'],
    calibrate: !!v.calibrate, calibrationOut: /** @type {string | undefined} */ (v['calibration-out']),
  };
}

/** @typedef {ReturnType<typeof captureOptions>} CaptureOptions */

/**
 * What the command says: JSON events on stdout (--progress json), else
 * text on stderr, with a live line rewritten in place on a terminal.
 * @param {CaptureOptions} o
 */
function progressOutput(o) {
  let live = false;
  const endLive = () => {
    if (live) process.stderr.write('\n'), (live = false);
  };
  return {
    /** @param {string} event @param {object} [detail] */
    emit(event, detail = {}) {
      if (o.json) process.stdout.write(`${JSON.stringify({ event, t: Date.now() / 1000, ...detail })}\n`);
    },
    /** A plain line (ends the live line first). @param {string} line */
    say(line) {
      if (o.json) return;
      if (live) process.stderr.write('\r\x1b[K');
      live = false;
      process.stderr.write(`${line}\n`);
    },
    /** The live line of an azimuth's coverage (terminals only). @param {any} c */
    showLive(c) {
      if (!o.tty) return;
      process.stderr.write(`\r\x1b[K${statusLine(c)}`);
      live = true;
    },
    endLive,
  };
}

/** @typedef {ReturnType<typeof progressOutput>} ProgressOutput */

/** @param {any} c coverage */
const statusLine = (c) => `${String(c.azimuthDeg).padStart(6)}°  [${bar(c.coveredDeg)}] ${c.coveredDeg.toFixed(0).padStart(3)}° covered, gap ${c.largestGapDeg.toFixed(0).padStart(3)}°, ${c.turns} turn${c.turns === 1 ? '' : 's'}, ${c.samples} samples`;

/**
 * The state one capture run shares between its steps: the session, where
 * it is saved, the azimuth being captured, and how it ends.
 * @param {CaptureOptions} o @param {CaptureSession} session @param {ProgressOutput} io
 */
function captureRun(o, session, io) {
  /** @type {(reason: string) => void} */
  let finish = () => {};
  const run = {
    o, session, io,
    current: o.columnMode ? NaN : session.currentAzimuthDeg,
    promptedTurn: false,
    lastData: 0,
    savedSamples: -1,
    ended: /** @type {Promise<string>} */ (new Promise((resolve) => { finish = resolve; })),
    /** @param {string} reason */
    finish: (reason) => finish(reason),
    index: () => session.azimuthsDeg.indexOf(run.current),
    /** Says which azimuth to capture now. @param {string} how */
    announce(how) {
      run.promptedTurn = false;
      io.emit('azimuth', { azimuthDeg: run.current, index: run.index(), of: o.columnMode ? null : session.azimuthsDeg.length, how });
      if (o.columnMode) io.say(`azimuth ${run.current}° (from the rig's ${o.azimuthColumn} column)`);
      else io.say(`azimuth ${run.current}° (${run.index() + 1} of ${session.azimuthsDeg.length}): roll the carrier at least one full turn, then press Enter`);
    },
    /** Saves atomically (a Ctrl-C during a write leaves the previous file). @param {string} why */
    save(why) {
      const text = JSON.stringify(session);
      try {
        writeFileSync(`${o.out}.tmp`, text);
        renameSync(`${o.out}.tmp`, o.out);
      } catch (e) {
        throw new CliError(`${o.out}: cannot write: ${/** @type {Error} */ (e).message}`);
      }
      run.savedSamples = session.totalSamples;
      io.emit('saved', { path: o.out, samples: session.totalSamples, azimuths: session.azimuthsDeg.length, why });
    },
  };
  return run;
}

/** @typedef {ReturnType<typeof captureRun>} CaptureRun */

/** Coverage and turns of the session, reported; a complete turn prompts for the next azimuth. @param {CaptureRun} run */
function followSession(run) {
  const { o, session, io } = run;
  session.addEventListener('coverage', (e) => {
    const c = /** @type {any} */ (e).detail;
    io.emit('coverage', {
      azimuthDeg: c.azimuthDeg, samples: c.samples, coveredDeg: c.coveredDeg, largestGapDeg: c.largestGapDeg, turns: c.turns,
    });
    if (c.azimuthDeg === run.current) io.showLive(c);
  });
  session.addEventListener('turn', (e) => {
    const d = /** @type {any} */ (e).detail;
    io.emit('turn', d);
    if (!o.tty) io.say(`  ${d.azimuthDeg}°: ${d.turns} complete turn${d.turns === 1 ? '' : 's'}`);
    if (!o.columnMode && d.azimuthDeg === run.current && !run.promptedTurn) {
      run.promptedTurn = true;
      const i = run.index();
      const next = i + 1 < session.azimuthsDeg.length ? `Enter: next azimuth (${session.azimuthsDeg[i + 1]}°)` : 'Enter: finish';
      io.emit('prompt', { azimuthDeg: run.current, message: next });
      if (o.tty) io.say(`  turn complete at ${run.current}°; ${next}`);
    }
  });
}

/** Opens the port (CliError naming it when that fails). @param {CaptureRun} run */
async function openLink(run) {
  const { o, session } = run;
  try {
    return await captureSerialPort(o.port, { session, baudRate: o.baudRate, parser: o.parser, reconnect: o.reconnect });
  } catch (e) {
    const err = /** @type {any} */ (e);
    session.close();
    throw new CliError(`${o.port}: cannot open: ${err.message}${err.code && !String(err.message).includes(err.code) ? ` (${err.code})` : ''}`);
  }
}

/**
 * In column mode, the rig moved on when another azimuth's samples grow.
 * @param {CaptureRun} run @param {Map<number, number>} counts samples per azimuth after the last chunk
 */
function followAzimuthColumn(run, counts) {
  const { session, io } = run;
  let moved = NaN;
  for (const a of session.azimuthsDeg) {
    const n = session.sets.get(a).count;
    if (n > (counts.get(a) ?? 0) && a !== run.current) moved = a;
    counts.set(a, n);
  }
  if (Number.isNaN(moved)) return;
  io.endLive();
  const first = Number.isNaN(run.current);
  run.current = moved;
  if (!first) run.save('azimuth');
  run.announce('column');
  session.flushCoverage();
}

/** The port's events, reported; a disconnect saves. @param {CaptureRun} run @param {any} link */
function followLink(run, link) {
  const { o, session, io } = run;
  const counts = new Map();
  link.addEventListener('data', () => {
    run.lastData = Date.now();
    if (o.columnMode) followAzimuthColumn(run, counts);
  });
  link.addEventListener('rejected', (/** @type {any} */ e) => {
    for (const r of e.detail.lines) {
      io.emit('rejected', { line: r.line, code: r.code, message: r.message });
      io.say(`magcal capture: ${o.port}: line ${r.line}: ${r.message} (${r.code})`);
    }
  });
  link.addEventListener('error', (/** @type {any} */ e) => {
    const err = e.detail.error;
    if (err && err.disconnected) return; // reported as a disconnect
    io.emit('error', { message: String(err?.message ?? err), code: err?.code ?? null });
  });
  link.addEventListener('disconnect', (/** @type {any} */ e) => {
    const d = e.detail;
    io.emit('disconnect', { reason: d.result.reason, message: String(d.result.error?.message ?? ''), samples: session.totalSamples });
    io.say(`magcal capture: ${o.port} lost (${d.result.error?.message ?? d.result.reason}); ${o.reconnect ? 'waiting for it to come back' : 'ending'} (${session.totalSamples} samples kept)`);
    run.save('disconnect');
  });
  link.addEventListener('open', (/** @type {any} */ e) => {
    const d = e.detail;
    io.emit('open', { port: o.port, baudRate: o.baudRate, connection: d.connection });
    io.say(`magcal capture: ${o.port} open again (connection ${d.connection})`);
  });
  link.done.then(() => run.finish('port-closed'), () => run.finish('port-closed'));
}

/** One command line on stdin: Enter (next), r (redo), b (back), q (finish). @param {CaptureRun} run @param {string} raw */
function onCommand(run, raw) {
  const { o, session, io } = run;
  const cmd = raw.trim().toLowerCase();
  if (cmd === 'q' || cmd === 'quit' || cmd === 'stop') return run.finish('stopped');
  if (o.columnMode) return;
  session.flushCoverage();
  if (cmd === '' || cmd === 'n' || cmd === 'next') {
    if (run.index() + 1 >= session.azimuthsDeg.length) return run.finish('complete');
    run.current = session.nextAzimuth();
  } else if (cmd === 'b' || cmd === 'back') {
    run.current = session.previousAzimuth();
  } else if (cmd === 'r' || cmd === 'redo') {
    run.current = session.redo(run.current);
  } else return io.say(`magcal capture: '${raw.trim()}': Enter = next azimuth, r = redo, b = back, q = finish`);
  io.endLive();
  run.save('azimuth');
  run.announce(cmd === '' ? 'enter' : cmd);
}

/** Enter and commands on stdin (a rig script may write them too); returns the function that stops reading. @param {CaptureRun} run */
function readCommands(run) {
  if (process.stdin.destroyed) return () => {};
  let pending = '';
  const onStdin = (/** @type {Buffer} */ chunk) => {
    pending += chunk.toString('utf8');
    let nl;
    while ((nl = pending.indexOf('\n')) >= 0) {
      const line = pending.slice(0, nl);
      pending = pending.slice(nl + 1);
      onCommand(run, line);
    }
  };
  process.stdin.on('data', onStdin);
  process.stdin.on('error', () => {});
  return () => {
    process.stdin.off('data', onStdin);
    process.stdin.destroy();
  };
}

/** A status event per 250 ms while samples come (for rig scripts), and the --idle end; returns the timer. @param {CaptureRun} run @param {any} link */
function statusTimer(run, link) {
  const { o, session } = run;
  let shown = -1;
  return setInterval(() => {
    const n = session.totalSamples;
    if (n !== shown) {
      shown = n;
      // Coverage is throttled per batch: bring it up to date once the data
      // pauses, so a turn completed by the last samples is reported.
      session.flushCoverage();
      run.io.emit('status', { azimuthDeg: Number.isNaN(run.current) ? null : run.current, samples: n, connected: link.capture !== null });
    }
    if (o.idleS > 0 && run.lastData > 0 && Date.now() - run.lastData > o.idleS * 1000) run.finish('idle');
  }, 250);
}

/** --calibrate: the calibration and its report; 1 when it cannot be computed (the samples stay saved). @param {CaptureRun} run */
async function calibrateAtEnd(run) {
  const { o, session, io } = run;
  try {
    const cal = session.calibrate();
    run.save('calibrated');
    const doc = calibrationToJSON(cal);
    if (o.calibrationOut !== undefined) {
      try {
        writeFileSync(o.calibrationOut, doc);
      } catch (e) {
        throw new CliError(`${o.calibrationOut}: cannot write: ${/** @type {Error} */ (e).message}`);
      }
    }
    io.emit('calibrated', { K: cal.K, b: cal.b, predictedRollRmsDeg: cal.report.predictedRollRmsDeg, quality: cal.report.quality.grade });
    // The report is the one magcal calibrate prints for the saved session:
    // the C++ CLI's, reading the file just saved (the core's turn selection).
    return o.json ? 0 : await runWasmCli(['calibrate', o.out]);
  } catch (e) {
    if (e instanceof CliError) throw e;
    const err = /** @type {any} */ (e);
    io.emit('error', { message: err.message, code: err.code ?? null });
    io.say(`magcal capture: cannot calibrate: ${err.message} (${err.code}); the samples are saved in ${o.out}`);
    return 1;
  }
}

/** The end: the session saved without empty azimuths, a summary, --calibrate. @param {CaptureRun} run @param {string} reason */
async function endCapture(run, reason) {
  const { o, session, io } = run;
  io.endLive();
  // Azimuths without a sample (the column mode's placeholder, a list not finished) are not saved.
  for (const a of [...session.azimuthsDeg]) if (session.samples(a).x.length === 0 && session.azimuthsDeg.length > 1) session.removeAzimuth(a);
  run.save('end');
  const summary = session.coverage().map((c) => ({ azimuthDeg: c.azimuthDeg, samples: c.samples, turns: c.turns, coveredDeg: c.coveredDeg }));
  io.say(`magcal capture: ${reason}; ${session.totalSamples} samples in ${session.azimuthsDeg.length} azimuths saved to ${o.out}`);
  for (const c of session.coverage()) io.say(statusLine(c));
  const status = o.calibrate ? await calibrateAtEnd(run) : 0;
  io.emit('end', { reason, samples: session.totalSamples, saved: run.savedSamples === session.totalSamples, azimuths: summary });
  return status;
}

/** @param {string[]} argv @param {() => Promise<any>} load */
export async function runCapture(argv, load) {
  const a = beginCommand('capture', argv);
  if (!a) return 0;
  const o = captureOptions(optionValues(a));
  const m = await load();
  // Column mode: azimuths come from the data (the first one replaces the placeholder 0).
  const session = new CaptureSession(m, { azimuthsDeg: o.columnMode ? [] : o.azimuths });
  const run = captureRun(o, session, progressOutput(o));
  followSession(run);
  const link = await openLink(run);
  run.io.emit('open', { port: o.port, baudRate: o.baudRate, connection: 1 });
  run.io.say(`magcal capture: ${o.port} open at ${o.baudRate} baud; Ctrl-C saves and ends`);
  if (!o.columnMode) run.announce('start');
  followLink(run, link);
  const stopReading = readCommands(run);
  const timer = statusTimer(run, link);
  let interrupts = 0;
  const onSigint = () => {
    if (++interrupts > 1) process.exit(130);
    run.finish('interrupted');
  };
  process.on('SIGINT', onSigint);

  const reason = await run.ended;
  clearInterval(timer);
  await link.stop();
  session.flushCoverage();
  stopReading();
  const status = await endCapture(run, reason);
  process.off('SIGINT', onSigint);
  session.close();
  return status;
}
