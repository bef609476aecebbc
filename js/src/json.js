/**
 * Calibration <-> JSON (docs/calibration-json.md, schema versions 1 and 2), the same
 * document the native CLI writes. One table drives writing, reading and the
 * checks, so the two directions cannot drift apart. Pure JS: no wasm needed.
 * @module magcal/json
 */
import { MagcalError } from './errors.js';
import { toJSONText } from './json-text.js';
import description from './generated/description.js';

export const SCHEMA = 'magcal.calibration';
/** The highest version read; a calibration without a correction is written as version 1. */
export const SCHEMA_VERSION = 2;
/** Same cap as the C API reader (16 MiB). */
const MAX_JSON_BYTES = 16 << 20;

// [json key, JS key, kind, nullable]; a kind is a type name or a nested
// table (an object) or [table] (an array of objects). 'num?' allows null (=
// NaN): writers store non-finite metrics as null. 'nullable': documents
// written before the field existed may lack it (null, NaN for a number).
// The tables come from the core's (src/generated/description.js, written
// by the wasm build), so they cannot drift from what the native CLI writes.
const OPTION_KIND = { choice: 'str', flag: 'bool', integer: 'int', real: 'num' };
const FIELD_KIND = { number: 'num?', count: 'int', flag: 'bool', vec2: 'vec2?', mat2: 'mat2?', text: 'str', indices: 'ints', texts: 'strs', rows: 'ints' };

const OPTIONS = description.options.calibration.filter((o) => o.inReport).map((o) => [o.name, o.js, OPTION_KIND[o.kind]]);

/** The core's field list as a table; a group's fields follow it, named "GROUP.NAME". */
function fieldTable(fields) {
  const table = [];
  for (let i = 0; i < fields.length; i++) {
    const f = fields[i];
    let kind = FIELD_KIND[f.kind];
    if (f.kind === 'group') {
      const children = [];
      while (i + 1 < fields.length && fields[i + 1].name.startsWith(`${f.name}.`)) children.push(fields[++i]);
      kind = fieldTable(children.map((c) => ({ ...c, name: c.name.slice(f.name.length + 1), js: c.js.split('.').pop() })));
    } else if (f.kind === 'sets') {
      kind = [AZIMUTH];
    }
    table.push([f.name, f.js, kind, f.optional ? 'nullable' : undefined]);
  }
  return table;
}
const AZIMUTH = fieldTable(description.azimuth);
const REPORT = fieldTable(description.report);
const OFFSET = [['m', 'm', 'vec2'], ['n', 'n', 'vec2']];
const CORRECTION = [['order', 'order', 'int'], ['constant_deg', 'constantDeg', 'num'], ['sin_deg', 'sinDeg', 'nums'], ['cos_deg', 'cosDeg', 'nums']];

const fail = (/** @type {string} */ m) => { throw new MagcalError('SCHEMA_ERROR', m); };
const what = (/** @type {unknown} */ v) => (v === null ? 'null' : Array.isArray(v) ? 'an array' : typeof v);

/**
 * Checks one value against its kind and converts it to the other naming
 * (`toJs`: snake_case -> camelCase; else the reverse). Non-finite numbers
 * are kept as NaN in JS and written as null.
 */
function convert(v, kind, path, toJs) {
  if (Array.isArray(kind)) {
    if (kind.length === 1 && Array.isArray(kind[0])) {
      if (!Array.isArray(v)) fail(`field "${path}" must be an array, got ${what(v)}`);
      return v.map((e, i) => convertObject(e, kind[0], `${path}[${i}]`, toJs));
    }
    return convertObject(v, kind, path, toJs);
  }
  const optionalNull = kind.endsWith('?');
  const k = optionalNull ? kind.slice(0, -1) : kind;
  switch (k) {
    case 'str':
      if (typeof v !== 'string') fail(`field "${path}" must be a string, got ${what(v)}`);
      return v;
    case 'bool':
      if (typeof v !== 'boolean') fail(`field "${path}" must be true or false, got ${what(v)}`);
      return v;
    case 'int':
      if (!Number.isInteger(v)) fail(`field "${path}" must be an integer, got ${JSON.stringify(v) ?? what(v)}`);
      return v;
    case 'num':
      if (v === null && optionalNull && toJs) return NaN;
      if (typeof v !== 'number' || (!optionalNull && !Number.isFinite(v))) fail(`field "${path}" must be a finite number, got ${JSON.stringify(v) ?? what(v)}`);
      return v;
    case 'vec2':
    case 'mat2': {
      const inner = k === 'vec2' ? (optionalNull ? 'num?' : 'num') : optionalNull ? 'vec2?' : 'vec2';
      if (!Array.isArray(v) || v.length !== 2)
        fail(`field "${path}" must be an array of 2 ${k === 'vec2' ? 'numbers' : 'rows [[k11, k12], [k21, k22]]'}`);
      return v.map((e, i) => convert(e, inner, `${path}[${i}]`, toJs));
    }
    case 'ints':
    case 'strs':
    case 'nums':
      if (!Array.isArray(v)) fail(`field "${path}" must be an array, got ${what(v)}`);
      return v.map((e, i) => convert(e, k === 'ints' ? 'int' : k === 'nums' ? 'num' : 'str', `${path}[${i}]`, toJs));
    default:
      throw new Error(`bad kind ${kind}`);
  }
}

function convertObject(o, table, path, toJs) {
  if (o === null || typeof o !== 'object' || Array.isArray(o)) fail(`field "${path}" must be an object, got ${what(o)}`);
  const out = {};
  for (const [jsonKey, jsKey, kind, nullable] of table) {
    const from = toJs ? jsonKey : jsKey;
    const p = path ? `${path}.${jsonKey}` : jsonKey;
    // A nullable field may be absent (a document older than the field): null,
    // or NaN for a number, as a null number reads. A present null stays null,
    // except for a number, which converts to NaN like any 'num?'.
    if (nullable && !(from in o)) {
      out[toJs ? jsKey : jsonKey] = kind === 'num?' && toJs ? NaN : null;
      continue;
    }
    if (nullable && o[from] === null && kind !== 'num?') {
      out[toJs ? jsKey : jsonKey] = null;
      continue;
    }
    if (!(from in o)) fail(`missing field "${p}"`);
    out[toJs ? jsKey : jsonKey] = convert(o[from], kind, p, toJs);
  }
  return out;
}

/**
 * Serialises a calibration (what calibrate() or calibrationFromJSON()
 * returns) to the versioned JSON document the native CLI also writes.
 * Throws MagcalError SCHEMA_ERROR naming the field when one is missing or
 * mistyped.
 * @param {any} calibration
 * @returns {string}
 */
export function calibrationToJSON(calibration) {
  if (calibration === null || typeof calibration !== 'object') fail('calibration must be an object');
  const corr = calibration.correction;
  const doc = { schema: SCHEMA, version: corr != null && corr.order > 0 ? 2 : 1 };
  if (!('K' in calibration)) fail('missing field "K"');
  if (!('b' in calibration)) fail('missing field "b"');
  doc.K = convert(calibration.K, 'mat2', 'K', false);
  doc.b = convert(calibration.b, 'vec2', 'b', false);
  const off = calibration.azimuthOffset;
  doc.azimuth_offset = off == null ? null : convertObject(off, OFFSET, 'azimuth_offset', false);
  if (corr != null && corr.order > 0) doc.correction = convertObject(corr, CORRECTION, 'correction', false);
  if (calibration.options != null) doc.options = convertObject(calibration.options, OPTIONS, 'options', false);
  if (calibration.report != null) doc.report = convertObject(calibration.report, REPORT, 'report', false);
  return toJSONText(doc);
}

/**
 * Reads a calibration JSON document (text, bytes or an already parsed
 * object). Requires `schema`, `version`, `K` and `b`; `options` and `report`
 * are checked when present; unknown keys are ignored. Throws MagcalError:
 * PARSE_ERROR for text that is not JSON, SCHEMA_ERROR (naming the field) for
 * a wrong schema, a future version or a missing or mistyped field.
 * @param {string | Uint8Array | object} json
 * @returns {any} a calibration usable with apply() and calibrationToJSON()
 */
export function calibrationFromJSON(json) {
  let doc = json;
  if (json instanceof Uint8Array) {
    // Fatal decoding: invalid UTF-8 is an error, as in the C API, never
    // silently replaced by U+FFFD.
    try {
      json = new TextDecoder('utf-8', { fatal: true }).decode(json);
    } catch {
      throw new MagcalError('PARSE_ERROR', 'calibration JSON is not valid UTF-8');
    }
  }
  if (typeof json === 'string') {
    if (json.length > MAX_JSON_BYTES)
      throw new MagcalError('LIMIT_EXCEEDED', `calibration document of ${json.length} characters exceeds ${MAX_JSON_BYTES}`);
    try {
      doc = JSON.parse(json);
    } catch (e) {
      throw new MagcalError('PARSE_ERROR', `calibration JSON is malformed: ${/** @type {Error} */ (e).message}`);
    }
  }
  if (doc === null || typeof doc !== 'object' || Array.isArray(doc)) fail('the document is not a JSON object');
  for (const key of ['schema', 'version', 'K', 'b']) if (!(key in doc)) fail(`missing required field "${key}"`);
  if (doc.schema !== SCHEMA) fail(`field "schema" must be "${SCHEMA}", got ${JSON.stringify(doc.schema)}`);
  if (!Number.isInteger(doc.version)) fail(`field "version" must be an integer, got ${JSON.stringify(doc.version)}`);
  if (doc.version > SCHEMA_VERSION)
    fail(`calibration schema version ${doc.version} is newer than this library (${SCHEMA_VERSION})`);
  if (doc.version < 1) fail(`calibration schema version ${doc.version} is not valid (>= 1)`);
  const cal = { K: convert(doc.K, 'mat2', 'K', true), b: convert(doc.b, 'vec2', 'b', true) };
  const off = doc.azimuth_offset;
  cal.azimuthOffset = off == null ? null : convertObject(off, OFFSET, 'azimuth_offset', true);
  if (doc.correction != null) {
    if (doc.version < 2) fail(`field "correction" needs schema version 2 (the document says ${doc.version})`);
    cal.correction = convertObject(doc.correction, CORRECTION, 'correction', true);
    for (const key of ['sinDeg', 'cosDeg'])
      if (cal.correction[key].length !== cal.correction.order)
        fail(`field "correction.${key === 'sinDeg' ? 'sin_deg' : 'cos_deg'}" must be an array of ${cal.correction.order} numbers`);
  }
  if (doc.options != null) cal.options = convertObject(doc.options, OPTIONS, 'options', true);
  if (doc.report != null) cal.report = convertObject(doc.report, REPORT, 'report', true);
  return cal;
}
