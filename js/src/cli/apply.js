/**
 * magcal apply: calibration JSON + samples -> CSV x,y,roll_deg (cli/apply.cpp).
 * @module magcal/cli/apply
 */
import { readFileSync } from 'node:fs';
import { beginCommand } from './definition.js';
import { calibrationFromJSON } from '../json.js';
import { UsageError, parseArgs, parserOptions, toDouble } from './args.js';
import { CliError, readSamples } from './input.js';
import { fmtF, fmtG } from './format.js';

/** @param {string[]} argv @param {() => Promise<any>} load */
export async function runApply(argv, load) {
  const a = beginCommand('apply', argv);
  if (!a) return 0;
  const calPath = a.values.get('calibration');
  if (calPath === undefined) throw new UsageError('option --calibration FILE.json is required');
  const heading = a.values.has('heading') ? toDouble('heading', /** @type {string} */ (a.values.get('heading'))) : NaN;
  const po = parserOptions(a);
  let cal;
  try {
    cal = calibrationFromJSON(readFileSync(calPath === '-' ? 0 : calPath, 'utf8'));
  } catch (e) {
    const err = /** @type {any} */ (e);
    throw new CliError(err.syscall ? `${calPath}: cannot open: ${err.message}` : `${calPath}: ${err.message} (${err.code})`);
  }
  const m = await load();
  // The core's rules, before any input is read (as the native CLI).
  const maxAngle = m.limits().maxAbsAngleDeg;
  if (Math.abs(heading) > maxAngle) throw new UsageError(`--heading ${heading} deg is beyond the limit +-${maxAngle} deg`);
  try {
    m.validateCalibration(cal);
  } catch (e) {
    const err = /** @type {any} */ (e);
    throw new CliError(`${calPath}: calibration document: ${err.message} (${err.code})`);
  }
  const fixed = Number.isFinite(heading);
  const out = ['x,y,roll_deg\n'];
  const flush = () => {
    process.stdout.write(out.join(''));
    out.length = 0;
  };
  const track = a.flags.has('track');
  if (track && a.values.has('heading')) throw new UsageError('--heading cannot be combined with --track');
  const method = a.values.get('track-method');
  if (method !== undefined) {
    if (!track) throw new UsageError('--track-method needs --track');
    if (method !== 'kalman' && method !== 'window') throw new UsageError(`--track-method: '${method}' is not kalman or window`);
  }
  let lag = 0;
  if (a.values.has('track-lag')) {
    const v = /** @type {string} */ (a.values.get('track-lag'));
    if (!track) throw new UsageError('--track-lag needs --track');
    lag = toDouble('track-lag', v);
    if (!(lag >= 0 && lag <= 3600)) throw new UsageError(`--track-lag: ${v} is not in [0, 3600] degrees`);
    if (lag > 0 && method !== undefined && method !== 'kalman') throw new UsageError('--track-lag needs --track-method kalman');
  }
  /** @type {import('../../index.d.ts').TrackerOptions} */
  const to = {};
  if (method !== undefined) to.method = /** @type {'kalman' | 'window'} */ (method);
  if (lag > 0) to.smoothLagDeg = lag;
  const tracker = track ? m.createTracker(cal, to) : null;
  // Smoothed: a row waits until its refined roll is ready.
  /** @type {number[]} */
  let pending = [];
  let pendingHead = 0;
  const printSmoothed = (/** @type {Float64Array} */ r) => {
    for (let k = 0; k < r.length; k++, pendingHead += 2) out.push(`${fmtG(pending[pendingHead], 10)},${fmtG(pending[pendingHead + 1], 10)},${fmtF(r[k], 6)}\n`);
    if (pendingHead > 1 << 16) (pending = pending.slice(pendingHead)), (pendingHead = 0);
    if (out.length > 4096) flush();
  };
  const trackSink = (/** @type {import('../../index.d.ts').ParsedBatch} */ b) => {
    // The tracker ignores any azimuth offset, so x,y do too (heading NaN).
    const r = m.apply(cal, b.x.subarray(0, b.count), b.y.subarray(0, b.count), { headingDeg: NaN });
    const tr = /** @type {import('../../index.d.ts').RollTracker} */ (tracker);
    const roll = tr.push(b.x.subarray(0, b.count), b.y.subarray(0, b.count));
    if (lag > 0) {
      for (let k = 0; k < r.x.length; k++) pending.push(r.x[k], r.y[k]);
      return printSmoothed(tr.smoothed());
    }
    for (let k = 0; k < r.x.length; k++) out.push(`${fmtG(r.x[k], 10)},${fmtG(r.y[k], 10)},${fmtF(roll[k], 6)}\n`);
    if (out.length > 4096) flush();
  };
  const sink = (/** @type {import('../../index.d.ts').ParsedBatch} */ b) => {
    if (track) return trackSink(b);
    // One call per run of equal headings, as the native CLI does.
    let i = 0;
    while (i < b.count) {
      const h = fixed ? heading : b.azimuthDeg[i];
      let j = i;
      while (j < b.count && (fixed || b.azimuthDeg[j] === h || (Number.isNaN(h) && Number.isNaN(b.azimuthDeg[j])))) j++;
      const r = m.apply(cal, b.x.subarray(i, j), b.y.subarray(i, j), { headingDeg: h });
      for (let k = 0; k < r.x.length; k++) out.push(`${fmtG(r.x[k], 10)},${fmtG(r.y[k], 10)},${fmtF(r.rollDeg[k], 6)}\n`);
      i = j;
    }
    if (out.length > 4096) flush();
  };
  let stats;
  try {
    stats = await readSamples('apply', a.positional[0], m, po, sink);
  } finally {
    // The last rows, also after a read error (as the native CLI): every
    // sample read gets its row.
    if (tracker && lag > 0) printSmoothed(tracker.finish());
    flush();
    if (tracker) tracker.close();
  }
  if (stats.samples === 0) throw new CliError(`${a.positional[0]}: no samples read`);
  return 0;
}
