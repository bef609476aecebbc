/**
 * magcal calibrate: file -> parser -> sets per azimuth -> calibrate -> report
 * (cli/calibrate.cpp, same options and JSON).
 * @module magcal/cli/calibrate
 */
import { writeFileSync, statSync } from 'node:fs';
import { beginCommand } from './definition.js';
import { calibrationToJSON } from '../json.js';
import { UsageError, parseArgs, parserOptions, toDouble, toInt } from './args.js';
import { CliError, readSamples } from './input.js';
import { printReport } from './report-text.js';
import { readSessionFile } from './capture.js';

/** CLI flags -> calibrate() options, with the native CLI's checks and messages. */
function optionsFrom(a, m) {
  /** @type {Record<string, unknown>} */
  const o = { preset: a.flags.has('document') ? 'document' : 'default' };
  const v = (/** @type {string} */ k) => a.values.get(k);
  const pick = (/** @type {string} */ flag, /** @type {string} */ key, /** @type {string[]} */ names, /** @type {string} */ what) => {
    if (!a.values.has(flag)) return;
    if (!names.includes(v(flag))) throw new UsageError(`option --${flag}: unknown ${what} '${v(flag)}' (${names.join(', ')})`);
    o[key] = v(flag);
  };
  pick('method', 'method', m.optionNames.method, 'method');
  pick('fit', 'fit', m.optionNames.fit, 'fit');
  pick('k-form', 'kForm', m.optionNames.kForm, 'form');
  if (a.values.has('radius')) {
    const r = v('radius');
    if (r === 'unit' || r === 'mean') o.radius = r;
    else {
      let x;
      try {
        x = toDouble('radius', r);
      } catch (e) {
        throw new UsageError(`${/** @type {Error} */ (e).message} (or unit, mean)`);
      }
      if (x <= 0) throw new UsageError(`option --radius: ${r} must be > 0`);
      Object.assign(o, { radius: 'reference', referenceRadius: x });
    }
  }
  pick('bias', 'bias', m.optionNames.bias, 'model');
  if (a.values.has('min-coverage')) {
    o.minCoverageDeg = toDouble('min-coverage', v('min-coverage'));
    if (o.minCoverageDeg < 0 || o.minCoverageDeg > 360) throw new UsageError(`option --min-coverage: ${v('min-coverage')} is out of range [0, 360]`);
  }
  if (a.values.has('outlier-sigma')) {
    o.outlierSigma = toDouble('outlier-sigma', v('outlier-sigma'));
    if (o.outlierSigma <= 0) throw new UsageError(`option --outlier-sigma: ${v('outlier-sigma')} must be > 0`);
  }
  if (a.values.has('max-iterations')) o.maxIterations = toInt('max-iterations', v('max-iterations'), 1, 10000);
  if (a.flags.has('no-outliers')) o.rejectOutliers = false;
  if (a.flags.has('no-offset-model')) o.offsetModel = false;
  if (a.flags.has('no-centre-drift')) o.centreDrift = false;
  if (a.flags.has('no-saturation')) o.excludeSaturated = false;
  return o;
}

/** True when both paths name the same existing file. @param {string} a @param {string} b */
function sameFile(a, b) {
  if (a === '-' || b === '-') return false;
  try {
    const x = statSync(a), y = statSync(b);
    return x.dev === y.dev && x.ino === y.ino;
  } catch {
    return false;
  }
}

/** @param {string[]} argv @param {() => Promise<any>} load */
export async function runCalibrate(argv, load) {
  const a = beginCommand('calibrate', argv);
  if (!a) return 0;
  const m = await load();
  const options = optionsFrom(a, m);
  const po = parserOptions(a);
  const setsBy = a.values.get('sets');
  if (setsBy !== undefined && setsBy !== 'azimuth' && setsBy !== 'turns') throw new UsageError(`option --sets: unknown value '${setsBy}' (azimuth, turns)`);
  const input = a.positional[0];
  if (a.values.has('out') && sameFile(input, /** @type {string} */ (a.values.get('out'))))
    throw new UsageError(`${a.values.get('out')}: is the input file; refusing to write the calibration over it`);
  const batches = [];
  // A session saved by magcal capture, or samples as text.
  const saved = readSessionFile(input, m);
  const stats = saved ? saved.stats : await readSamples('calibrate', input, m, po, (b) => b.count && batches.push(b));
  if (stats.samples === 0) throw new CliError(`${input}: no samples read`);
  let sets;
  try {
    sets = saved ? saved.sets : setsBy === 'turns' ? m.splitTurns(batches) : m.groupByAzimuth(batches, stats.labels);
  } catch (e) {
    const err = /** @type {any} */ (e);
    throw new CliError(`${input}: ${err.message} (${err.code})`);
  }
  let cal;
  try {
    cal = m.calibrate(sets, options, saved ? null : stats.counts);
  } catch (e) {
    const err = /** @type {any} */ (e);
    throw new CliError(`${input}: ${err.message} (${err.code})`);
  }
  const json = calibrationToJSON(cal);
  if (a.values.has('out')) {
    try {
      writeFileSync(a.values.get('out'), json);
    } catch (e) {
      throw new CliError(`${a.values.get('out')}: cannot write: ${/** @type {Error} */ (e).message}`);
    }
  }
  if (a.flags.has('json')) process.stdout.write(json);
  else process.stdout.write(printReport(input, cal));
  return 0;
}
