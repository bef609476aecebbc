/**
 * magcal verify: calibration + samples with a reference angle column ->
 * the calibrated roll's error against it (per azimuth, overall, a deviation
 * card, the deviation coefficients and the reference's lag), as the core's
 * text report or JSON (magcal::verification_text / _json through the wasm),
 * the same bytes as the native CLI (cli/verify.cpp).
 * @module magcal/cli/verify
 */
import { readFileSync } from 'node:fs';
import { beginCommand, optionValues } from './definition.js';
import { calibrationFromJSON } from '../json.js';
import { UsageError, toColumn, toDelimiter, toDouble, toInt } from './args.js';
import { CliError, readSamples } from './input.js';

/** Reads a calibration document, or the calibration inside a saved session. @param {string} path */
export function readCalibration(path) {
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

/** @param {string[]} argv @param {() => Promise<any>} load */
export async function runVerify(argv, load) {
  const a = beginCommand('verify', argv);
  if (!a) return 0;
  const v = optionValues(a), positionals = a.positional;
  if (v.calibration === undefined) throw new UsageError('option --calibration FILE.json is required');
  if (v.reference === undefined) throw new UsageError('option --reference COL is required');
  /** @type {Record<string, any>} */
  const o = {};
  if (v['reference-scale'] !== undefined) {
    o.referenceScale = toDouble('reference-scale', v['reference-scale']);
    if (o.referenceScale === 0) throw new UsageError('option --reference-scale: must not be 0');
  }
  if (v['reference-offset'] !== undefined) o.referenceOffsetDeg = toDouble('reference-offset', v['reference-offset']);
  if (v.zero !== undefined) {
    if (!['overall', 'azimuth', 'none'].includes(v.zero)) throw new UsageError(`option --zero: '${v.zero}' is not overall, azimuth or none`);
    o.zero = v.zero;
  }
  if (v.bins !== undefined) o.bins = toInt('bins', v.bins, 1, 3600);
  if (v.heading !== undefined) o.headingDeg = toDouble('heading', v.heading);
  if (v['fit-correction']) o.fitCorrection = true;
  /** @type {Record<string, string | number>} */
  const po = {};
  for (const [k, opt] of /** @type {const} */ ([['x', 'x'], ['y', 'y'], ['azimuth', 'azimuth'], ['reference', 'reference'], ['time', 'time-column']])) {
    const text = v[opt];
    if (text === undefined) continue;
    if (/^[-+]/.test(text)) throw new UsageError(`option --${opt}: '${text}' is neither a 0-based column index nor a column name`);
    po[k] = toColumn(text);
  }
  if (v.delimiter !== undefined) po.delimiter = toDelimiter(v.delimiter);
  const cal = readCalibration(v.calibration);
  const m = await load();
  await m.loadSimulator();
  const input = positionals[0];
  /** @type {number[][]} */
  const cols = [[], [], [], [], []];
  let anyTime = false;
  const stats = await readSamples('verify', input, m, po, (b) => {
    for (let i = 0; i < b.count; i++) {
      cols[0].push(b.x[i]), cols[1].push(b.y[i]), cols[2].push(b.azimuthDeg[i]), cols[3].push(b.reference[i]), cols[4].push(b.t[i]);
      anyTime ||= !Number.isNaN(b.t[i]);
    }
  });
  if (stats.samples === 0) throw new CliError(`${input}: no samples read`);
  let r;
  try {
    const samples = { x: cols[0], y: cols[1], azimuthDeg: stats.hasAzimuth ? cols[2] : null, t: anyTime ? cols[4] : null };
    r = m.verifyReport(cal, samples, cols[3], o, v.json ? 'json' : 'text', v.json || input !== '-' ? input : '<stdin>', String(v.reference));
  } catch (e) {
    const err = /** @type {any} */ (e);
    throw new CliError(`${input}: ${err.message} (${err.code})`);
  }
  process.stdout.write(r.text);
  return 0;
}
