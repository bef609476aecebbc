/**
 * The "magcal.session" JSON document, version 1: everything a capture
 * needs to continue after a reload or a crash. Samples are base64 doubles
 * (see encoding.js) so a round trip is bit for bit; every field is checked
 * on read and a failure names it.
 * @module magcal/capture/serialise
 */
import { MagcalError } from '../errors.js';
import { calibrationFromJSON, calibrationToJSON } from '../json.js';
import { decodeDoubles, encodeDoubles } from './encoding.js';

export const SESSION_SCHEMA = 'magcal.session';
export const SESSION_VERSION = 1;
/** A stored session larger than this is refused before parsing (256 MiB of text). */
const MAX_TEXT = 256 << 20;

const fail = (/** @type {string} */ m) => { throw new MagcalError('SCHEMA_ERROR', `session: ${m}`); };

/**
 * @param {any} session a CaptureSession
 * @returns {object}
 */
export function sessionToJSON(session) {
  return {
    schema: SESSION_SCHEMA,
    version: SESSION_VERSION,
    createdAt: session.createdAt,
    savedAt: new Date().toISOString(),
    options: { ...session.options, azimuthsDeg: [...session.azimuthsDeg] },
    currentAzimuthDeg: session.currentAzimuthDeg,
    sourceFormat: session.sourceFormat,
    totalSamples: session.totalSamples,
    azimuths: session.azimuthsDeg.map((/** @type {number} */ a) => {
      const s = session.sets.get(a);
      return {
        azimuthDeg: a, count: s.count, selection: s.selection,
        x: encodeDoubles(s.x.view()), y: encodeDoubles(s.y.view()), t: encodeDoubles(s.t.view()),
      };
    }),
    calibration: session.calibration ? JSON.parse(calibrationToJSON(session.calibration)) : null,
    calibrationCurrent: session.calibrationCurrent,
  };
}

/** @param {any} v @param {string} path @param {string} type */
function need(v, path, type) {
  const ok = type === 'array' ? Array.isArray(v) : type === 'object' ? v !== null && typeof v === 'object' && !Array.isArray(v)
    : type === 'int' ? Number.isSafeInteger(v) && v >= 0 : type === 'number' ? typeof v === 'number' && Number.isFinite(v) : typeof v === type;
  if (!ok) fail(`field "${path}" must be ${type === 'int' ? 'a non-negative integer' : `a${/^[aeiou]/.test(type) ? 'n' : ''} ${type}`}, got ${JSON.stringify(v) ?? typeof v}`);
  return v;
}

/**
 * A column of the document: base64 text (the JSON form), or a Float64Array
 * of `count` doubles (the binary form a store such as IndexedDB keeps).
 * @param {any} v @param {number} count @param {(m: string) => never} f
 */
function column(v, count, f) {
  if (!(v instanceof Float64Array)) return decodeDoubles(v, count, f);
  if (v.length !== count) f(`holds ${v.length} doubles, expected ${count}`);
  return v;
}

/**
 * @param {any} Session the CaptureSession class
 * @param {any} magcal
 * @param {string | object} json the document; its columns base64 text or Float64Arrays
 */
export function sessionFromJSON(Session, magcal, json) {
  const steps = build(Session, magcal, json);
  let r = steps.next();
  while (!r.done) r = steps.next();
  return r.value;
}

/**
 * sessionFromJSON in steps: `pause()` is awaited after each azimuth's
 * samples are read (a page yields there, so that a large session is not
 * one long task).
 * @param {any} Session @param {any} magcal @param {string | object} json
 * @param {() => Promise<unknown>} pause
 */
export async function sessionFromJSONAsync(Session, magcal, json, pause) {
  const steps = build(Session, magcal, json);
  let r = steps.next();
  while (!r.done) {
    try {
      await pause();
    } catch (e) {
      steps.return(undefined);
      throw e;
    }
    r = steps.next();
  }
  return r.value;
}

/**
 * @param {any} Session @param {any} magcal @param {string | object} json
 * @returns {Generator<undefined, any, undefined>}
 */
function* build(Session, magcal, json) {
  let doc = json;
  if (typeof json === 'string') {
    if (json.length > MAX_TEXT) throw new MagcalError('LIMIT_EXCEEDED', `session document of ${json.length} characters exceeds ${MAX_TEXT}`);
    try {
      doc = JSON.parse(json);
    } catch (e) {
      throw new MagcalError('PARSE_ERROR', `session JSON is malformed: ${/** @type {Error} */ (e).message}`);
    }
  }
  need(doc, '(document)', 'object');
  const d = /** @type {any} */ (doc);
  if (d.schema !== SESSION_SCHEMA) fail(`field "schema" must be "${SESSION_SCHEMA}", got ${JSON.stringify(d.schema)}`);
  if (!Number.isInteger(d.version) || d.version < 1) fail(`field "version" must be an integer >= 1, got ${JSON.stringify(d.version)}`);
  if (d.version > SESSION_VERSION) fail(`version ${d.version} is newer than this library reads (${SESSION_VERSION})`);
  need(d.options, 'options', 'object');
  need(d.azimuths, 'azimuths', 'array');
  need(d.currentAzimuthDeg, 'currentAzimuthDeg', 'number');
  /** @type {any} */
  let session;
  try {
    session = new Session(magcal, { ...d.options, azimuthsDeg: d.azimuths.map((/** @type {any} */ a, /** @type {number} */ i) => need(a?.azimuthDeg, `azimuths[${i}].azimuthDeg`, 'number')) });
  } catch (e) {
    if (e instanceof MagcalError && e.code === 'INVALID_ARGUMENT') fail(`field "options": ${e.message}`);
    throw e;
  }
  try {
    yield;
    for (let i = 0; i < d.azimuths.length; i++) {
      const a = d.azimuths[i];
      const p = `azimuths[${i}]`;
      need(a, p, 'object');
      const count = need(a.count, `${p}.count`, 'int');
      const cols = ['x', 'y', 't'].map((k) => column(a[k], count, (m) => fail(`field "${p}.${k}" ${m}`)));
      for (let j = 0; j < count; j++)
        if (!Number.isFinite(cols[0][j]) || !Number.isFinite(cols[1][j])) fail(`field "${p}" sample ${j} is not finite`);
      if (a.selection !== 'all' && !(Number.isSafeInteger(a.selection) && a.selection >= 0))
        fail(`field "${p}.selection" must be "all" or a turn index, got ${JSON.stringify(a.selection)}`);
      const s = session.sets.get(a.azimuthDeg);
      if (count > session.options.maxSamplesPerAzimuth) fail(`field "${p}.count" ${count} exceeds options.maxSamplesPerAzimuth`);
      for (const [k, col] of [['x', cols[0]], ['y', cols[1]], ['t', cols[2]]]) {
        s[k].reserve(count);
        s[k].data.set(col);
        s[k].length = count;
      }
      s.selection = a.selection;
      yield;
      yield* s.rebuildSteps();
      yield;
    }
    if (session.totalSamples > session.options.maxTotalSamples) fail('the samples exceed options.maxTotalSamples');
    if (!session.sets.has(d.currentAzimuthDeg)) fail(`field "currentAzimuthDeg" ${d.currentAzimuthDeg} is not one of the azimuths`);
    session.currentAzimuthDeg = d.currentAzimuthDeg;
    if (d.sourceFormat != null) {
      need(d.sourceFormat, 'sourceFormat', 'object');
      need(d.sourceFormat.header, 'sourceFormat.header', 'array').forEach((/** @type {any} */ h, /** @type {number} */ i) => need(h, `sourceFormat.header[${i}]`, 'string'));
      need(d.sourceFormat.delimiter, 'sourceFormat.delimiter', 'string');
      session.sourceFormat = { header: [...d.sourceFormat.header], delimiter: d.sourceFormat.delimiter };
    }
    if (d.createdAt != null) session.createdAt = String(d.createdAt);
    if (d.calibration != null) {
      try {
        session.calibration = calibrationFromJSON(d.calibration);
      } catch (e) {
        fail(`field "calibration": ${/** @type {Error} */ (e).message}`);
      }
      if (d.calibrationCurrent === true) session.calibrationRevision = session.revision;
    }
  } catch (e) {
    session.close();
    throw e;
  }
  return session;
}
