/**
 * magcal verify: calibration + samples with a reference angle column ->
 * the calibrated roll's error against it (per azimuth, overall, a deviation
 * card and the deviation coefficients), as text or JSON. See ../verify.js.
 * @module magcal/cli/verify
 */
import { readFileSync } from 'node:fs';
import { beginCommand, optionValues } from './definition.js';
import { calibrationFromJSON } from '../json.js';
import { verify } from '../verify.js';
import { UsageError, toColumn, toDelimiter, toDouble, toInt } from './args.js';
import { CliError, readSamples } from './input.js';
import { fmtF, pad } from './format.js';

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
  /** @type {Parameters<typeof verify>[3]} */
  const o = {};
  if (v['reference-scale'] !== undefined) {
    o.referenceScale = toDouble('reference-scale', v['reference-scale']);
    if (o.referenceScale === 0) throw new UsageError('option --reference-scale: must not be 0');
  }
  if (v['reference-offset'] !== undefined) o.referenceOffsetDeg = toDouble('reference-offset', v['reference-offset']);
  if (v.zero !== undefined) {
    if (!['overall', 'azimuth', 'none'].includes(v.zero)) throw new UsageError(`option --zero: '${v.zero}' is not overall, azimuth or none`);
    o.zero = /** @type {'overall' | 'azimuth' | 'none'} */ (v.zero);
  }
  if (v.bins !== undefined) o.bins = toInt('bins', v.bins, 1, 3600);
  if (v.heading !== undefined) o.headingDeg = toDouble('heading', v.heading);
  /** @type {Record<string, string | number>} */
  const po = { time: toColumn(v.reference) };
  for (const k of /** @type {const} */ (['x', 'y', 'azimuth'])) if (v[k] !== undefined) po[k] = toColumn(/** @type {string} */ (v[k]));
  if (v.delimiter !== undefined) po.delimiter = toDelimiter(v.delimiter);
  const cal = readCalibration(v.calibration);
  const m = await load();
  const input = positionals[0];
  // The reference column is read as the parser's time column: the same
  // row gives x, y, the azimuth and the reference, or is rejected whole.
  /** @type {number[][]} */
  const cols = [[], [], [], []];
  const stats = await readSamples('verify', input, m, po, (b) => {
    for (let i = 0; i < b.count; i++) cols[0].push(b.x[i]), cols[1].push(b.y[i]), cols[2].push(b.azimuthDeg[i]), cols[3].push(b.t[i]);
  });
  if (stats.samples === 0) throw new CliError(`${input}: no samples read`);
  if (cols[3].every((t) => Number.isNaN(t))) throw new CliError(`${input}: no reference column '${v.reference}' (give --reference as a header name or a 0-based index)`);
  let r;
  try {
    r = verify(cal, { x: cols[0], y: cols[1], azimuthDeg: stats.hasAzimuth ? cols[2] : undefined }, cols[3], o);
  } catch (e) {
    const err = /** @type {any} */ (e);
    throw new CliError(`${input}: ${err.message} (${err.code})`);
  }
  if (v.json) {
    const { rollDeg, errorDeg, ...rest } = r;
    process.stdout.write(`${JSON.stringify({ schema: 'magcal.verification', version: 1, input, reference: v.reference, ...rest }, (k, x) => (typeof x === 'number' && !Number.isFinite(x) ? null : x), 2)}\n`);
  } else process.stdout.write(printVerification(input, String(v.reference), r));
  return 0;
}

/**
 * The text report.
 * @param {string} input @param {string} reference @param {ReturnType<typeof verify>} r
 */
export function printVerification(input, reference, r) {
  const f = fmtF;
  const zeroText = { overall: 'the overall mean offset removed', azimuth: "each azimuth's mean offset removed", none: 'no offset removed' }[r.zero];
  const out = [];
  out.push(`magcal verification of ${input === '-' ? '<stdin>' : input} against '${reference}': ${r.samples} samples, ${r.azimuths.length} azimuth${r.azimuths.length === 1 ? '' : 's'}${r.skipped ? `, ${r.skipped} skipped (not finite)` : ''}`);
  out.push(`error = calibrated roll - reference, degrees, in (-180, 180]; rms and max with ${zeroText}`, '');
  const row = (/** @type {string} */ name, /** @type {any} */ g) =>
    [name.padStart(8), pad(g.count, 8), f(g.meanDeg, 4, 10), f(g.rmsDeg, 4, 9), f(g.maxDeg, 4, 9), f(g.rawRmsDeg, 4, 9)].join(' ');
  out.push(['azimuth', 'samples', 'mean_off', 'rms', 'max', 'raw_rms'].map((h, i) => pad(h, [8, 8, 10, 9, 9, 9][i])).join(' '));
  for (const a of r.azimuths) out.push(row(a.azimuthDeg === null ? '-' : f(a.azimuthDeg, 2), a));
  out.push(row('overall', r.overall), '');
  out.push(`deviation card: error by calibrated roll, ${r.card.length} bins of ${fmtF(360 / r.card.length, 1)} deg`);
  out.push(['from', 'to', 'samples', 'mean', 'rms', 'max'].map((h, i) => pad(h, [8, 8, 8, 10, 9, 9][i])).join(' '));
  for (const c of r.card)
    out.push([f(c.fromDeg, 1, 8), f(c.toDeg, 1, 8), pad(c.count, 8), c.count ? f(c.meanDeg, 4, 10) : pad('-', 10), c.count ? f(c.rmsDeg, 4, 9) : pad('-', 9), c.count ? f(c.maxDeg, 4, 9) : pad('-', 9)].join(' '));
  out.push('');
  const c = r.coefficients;
  if (c) {
    out.push('deviation coefficients, error = A + B sin r + C cos r + D sin 2r + E cos 2r (r = calibrated roll):');
    out.push(`  A ${f(c.A, 4)}  B ${f(c.B, 4)}  C ${f(c.C, 4)}  D ${f(c.D, 4)}  E ${f(c.E, 4)} deg`);
    out.push(`  after removing the fitted deviation: ${f(r.residualRmsDeg, 4)} deg RMS`);
  } else out.push('deviation coefficients: not determined (the rolls do not span enough of a turn)');
  return out.join('\n') + '\n';
}
