/**
 * A capture session: samples grouped per azimuth while a person rolls the
 * carrier, live coverage and turn detection, then calibrate(). Event based
 * (EventTarget) so the same class drives a web page and a Node test rig.
 * @module magcal/capture/session
 */
import { MagcalError } from '../errors.js';
import { disposeSymbol } from '../dispose.js';
import { AzimuthSet } from './azimuth-set.js';
import { sessionFromJSON, sessionFromJSONAsync, sessionToJSON } from './serialise.js';
import { fnv1a } from './encoding.js';
import description from '../generated/description.js';

/** The document's eight azimuths. */
export const DEFAULT_AZIMUTHS = Object.freeze([0, 45, 90, 135, 180, 225, 270, 315]);

/** Session defaults; every one can be overridden in the constructor. */
export const SESSION_DEFAULTS = Object.freeze({
  azimuthsDeg: DEFAULT_AZIMUTHS,
  /**
   * 24 bytes a sample (x, y, t doubles): 500k samples = 12 MB per azimuth
   * (its columns grow by doubling, so up to 12.6 MB reserved), 5000 s at
   * 100 Hz; 4M in all = 96 MB, room for 8 x 400,000 (76.8 MB). The core's
   * (magcal/limits.hpp, through the build's description), which the CLIs'
   * session reader enforces.
   */
  maxSamplesPerAzimuth: description.session?.maxSamplesPerAzimuth,
  maxTotalSamples: description.session?.maxTotalSamples,
  /** Refit the live ellipse every this many samples (1 = after each one). */
  refitEvery: 1,
  /** Coverage (O(n) in wasm) is recomputed every this many samples of a set... */
  coverageEvery: 25,
  /** ...and at most once per this many ms per set (0: no time limit), so 1 kHz input stays cheap. */
  coverageIntervalMs: 100,
  liveFitMethod: 'taubin',
  /** 'all' turns, or 'one' (the first complete turn, as the document does). */
  turnSelection: 'all',
  /** Passed to magcal.calibrate(). */
  calibrateOptions: {},
});

const bad = (/** @type {string} */ m) => { throw new MagcalError('INVALID_ARGUMENT', m); };
const now = () => (typeof performance !== 'undefined' ? performance.timeOrigin + performance.now() : Date.now()) / 1000;
const clockMs = () => (typeof performance !== 'undefined' ? performance.now() : Date.now());
const countOf = (/** @type {number} */ n, /** @type {string} */ name) => `${n} ${name}${n === 1 ? '' : 's'}`;

/** @param {number} az */
function checkAzimuth(az) {
  if (typeof az !== 'number' || !Number.isFinite(az)) bad(`azimuth must be a finite number of degrees, got ${String(az)}`);
  return az;
}

/** @param {any} options */
function resolveOptions(options) {
  if (options != null && (typeof options !== 'object' || Array.isArray(options))) bad('options must be an object');
  const o = { ...SESSION_DEFAULTS };
  for (const [k, v] of Object.entries(options || {})) {
    if (!(k in SESSION_DEFAULTS)) bad(`unknown session option '${k}'; known: ${Object.keys(SESSION_DEFAULTS).join(', ')}`);
    if (v !== undefined) /** @type {any} */ (o)[k] = v;
  }
  const list = Array.from(/** @type {any} */ (o.azimuthsDeg), checkAzimuth);
  if (new Set(list).size !== list.length) bad(`azimuthsDeg has duplicates: ${list.join(', ')}`);
  o.azimuthsDeg = list;
  if (!(typeof o.coverageIntervalMs === 'number' && o.coverageIntervalMs >= 0)) bad(`options.coverageIntervalMs must be a number >= 0, got ${String(o.coverageIntervalMs)}`);
  for (const k of ['maxSamplesPerAzimuth', 'maxTotalSamples', 'refitEvery', 'coverageEvery']) {
    const v = /** @type {any} */ (o)[k];
    if (!Number.isSafeInteger(v) || v < 1) bad(`options.${k} must be a positive integer, got ${String(v)}`);
  }
  if (o.turnSelection !== 'all' && o.turnSelection !== 'one') bad(`options.turnSelection must be 'all' or 'one', got ${String(o.turnSelection)}`);
  if (o.calibrateOptions === null || typeof o.calibrateOptions !== 'object') bad('options.calibrateOptions must be an object');
  return o;
}

/**
 * Samples per azimuth with a live fit and coverage. Events (CustomEvent,
 * `detail` as described): 'samples' {added, total, azimuthDeg}, 'coverage'
 * (one azimuth's coverage), 'turn' {azimuthDeg, turns}, 'azimuth'
 * {azimuthDeg, index}, 'change' {reason} after anything persisted changes,
 * 'calibrated' {calibration}.
 */
export class CaptureSession extends EventTarget {
  /**
   * @param {import('../../index.d.ts').Magcal} magcal from createMagcal()
   * @param {Partial<typeof SESSION_DEFAULTS>} [options]
   */
  constructor(magcal, options) {
    super();
    if (!magcal || typeof magcal.createLiveFit !== 'function') bad('CaptureSession needs the object createMagcal() resolves to');
    this.magcal = magcal;
    this.options = resolveOptions(options);
    /** @type {Map<number, AzimuthSet>} */
    this.sets = new Map();
    /** @type {number[]} */
    this.azimuthsDeg = [];
    for (const az of this.options.azimuthsDeg) this.addAzimuth(az, { silent: true });
    this.currentAzimuthDeg = this.azimuthsDeg.length ? this.azimuthsDeg[0] : 0;
    if (!this.azimuthsDeg.length) this.addAzimuth(0, { silent: true });
    /** Column layout learnt from a stream's header, reused when a port reconnects mid-line. */
    this.sourceFormat = /** @type {{header: string[], delimiter: string} | null} */ (null);
    /** @type {any} */
    this.calibration = null;
    /** Bumped on every change; the calibration is current while it matches. */
    this.revision = 0;
    this.calibrationRevision = -1;
    this.createdAt = new Date().toISOString();
    /** @type {Map<number, {at: number, turns: number, ms: number}>} */
    this.coverageSeen = new Map();
  }

  /** Total samples over all azimuths. */
  get totalSamples() {
    let n = 0;
    for (const s of this.sets.values()) n += s.count;
    return n;
  }

  /** True when the calibration was computed from the samples as they are now. */
  get calibrationCurrent() {
    return this.calibration !== null && this.calibrationRevision === this.revision;
  }

  /** @param {string} type @param {object} detail */
  emit(type, detail) {
    this.dispatchEvent(new CustomEvent(type, { detail }));
  }

  /** @param {string} reason */
  changed(reason) {
    this.revision++;
    this.emit('change', { reason, revision: this.revision });
  }

  /** @param {number} az */
  set(az) {
    const s = this.sets.get(az);
    if (!s) bad(`azimuth ${az}° is not in this session (azimuths: ${this.azimuthsDeg.join(', ')})`);
    return /** @type {AzimuthSet} */ (s);
  }

  /**
   * Adds an azimuth to the list (no-op if present).
   * @param {number} az degrees
   * @param {{silent?: boolean}} [opts]
   */
  addAzimuth(az, opts) {
    checkAzimuth(az);
    if (this.sets.has(az)) return;
    const s = new AzimuthSet(this.magcal, az, this.options);
    if (this.options.turnSelection === 'one') s.selection = 0;
    this.sets.set(az, s);
    this.azimuthsDeg.push(az);
    if (!opts?.silent) this.changed('azimuth-added');
  }

  /** Removes an azimuth and its samples. @param {number} az */
  removeAzimuth(az) {
    const s = this.set(az);
    if (this.azimuthsDeg.length === 1) bad('a session keeps at least one azimuth');
    s.close();
    this.sets.delete(az);
    this.azimuthsDeg = this.azimuthsDeg.filter((a) => a !== az);
    if (this.currentAzimuthDeg === az) this.currentAzimuthDeg = this.azimuthsDeg[0];
    this.changed('azimuth-removed');
  }

  /**
   * Makes `az` the azimuth new samples go to (added to the list if new).
   * @param {number} az degrees
   */
  setAzimuth(az) {
    this.addAzimuth(az, { silent: true });
    this.flushCoverage();
    this.currentAzimuthDeg = az;
    this.emit('azimuth', { azimuthDeg: az, index: this.azimuthsDeg.indexOf(az) });
    this.changed('azimuth');
    return az;
  }

  /** Moves to the next azimuth of the list (wrapping); returns it. */
  nextAzimuth() {
    const i = this.azimuthsDeg.indexOf(this.currentAzimuthDeg);
    return this.setAzimuth(this.azimuthsDeg[(i + 1) % this.azimuthsDeg.length]);
  }

  /** Moves to the previous azimuth of the list (wrapping); returns it. */
  previousAzimuth() {
    const i = this.azimuthsDeg.indexOf(this.currentAzimuthDeg);
    const n = this.azimuthsDeg.length;
    return this.setAzimuth(this.azimuthsDeg[(i + n - 1) % n]);
  }

  /** Deletes an azimuth's samples (the azimuth stays in the list). @param {number} az */
  discard(az) {
    this.set(az).clear();
    if (this.options.turnSelection === 'one') this.set(az).selection = 0;
    this.coverageSeen.delete(az);
    this.emit('coverage', this.set(az).coverage());
    this.changed('discard');
  }

  /** Discards an azimuth's samples and makes it current, to capture it again. @param {number} az */
  redo(az) {
    this.discard(az);
    return this.setAzimuth(az);
  }

  /** Makes an azimuth current keeping its samples: new ones are appended. @param {number} az */
  append(az) {
    this.set(az);
    return this.setAzimuth(az);
  }

  /**
   * Chooses what calibrate() uses at an azimuth: 'all' samples or one
   * complete turn by 0-based index.
   * @param {number} az @param {'all' | number} selection
   */
  selectTurns(az, selection) {
    if (selection !== 'all' && !(Number.isSafeInteger(selection) && selection >= 0))
      bad(`selection must be 'all' or a turn index >= 0, got ${String(selection)}`);
    const s = this.set(az);
    s.selection = selection;
    s.coverageAt = -1;
    this.emit('coverage', s.coverage());
    this.changed('selection');
  }

  /** @param {number} x @param {number} y @param {number} [t] */
  addSample(x, y, t) {
    return this.addSamples({ x: [x], y: [y], t: t === undefined ? undefined : [t] });
  }

  /**
   * Appends samples to the current azimuth, or to the azimuth of each sample
   * when `azimuthDeg` holds one (a recorded CSV's column; NaN = current).
   * A timestamp that is absent or NaN becomes the receive time (epoch s).
   * Accepts samples up to the caps, then throws LIMIT_EXCEEDED with
   * details {accepted, rejected}.
   * @param {{x: ArrayLike<number>, y: ArrayLike<number>, t?: ArrayLike<number>, azimuthDeg?: ArrayLike<number>}} batch
   * @returns {number} samples added
   */
  addSamples(batch) {
    const { x, y, t, azimuthDeg } = batch || /** @type {any} */ ({});
    if (!x || !y || typeof x.length !== 'number' || x.length !== y.length) bad('addSamples needs x and y of the same length');
    const n = x.length;
    for (let i = 0; i < n; i++)
      if (!Number.isFinite(x[i]) || !Number.isFinite(y[i]))
        throw new MagcalError('NON_FINITE', `sample ${i} is not finite (x = ${x[i]}, y = ${y[i]}); nothing was added`);
    const stamp = now();
    let total = this.totalSamples;
    let added = 0;
    /** @type {Set<AzimuthSet>} */
    const touched = new Set();
    let limit = '';
    for (let i = 0; i < n; i++) {
      const a = azimuthDeg && Number.isFinite(azimuthDeg[i]) ? azimuthDeg[i] : this.currentAzimuthDeg;
      if (!this.sets.has(a)) this.addAzimuth(a, { silent: true });
      const s = /** @type {AzimuthSet} */ (this.sets.get(a));
      if (total >= this.options.maxTotalSamples) {
        limit = `the session holds ${total} samples, its maxTotalSamples cap`;
        break;
      }
      if (s.count >= this.options.maxSamplesPerAzimuth) {
        limit = `azimuth ${a}° holds ${s.count} samples, the maxSamplesPerAzimuth cap`;
        break;
      }
      const ti = t && Number.isFinite(t[i]) ? t[i] : stamp;
      s.push(x[i], y[i], ti);
      touched.add(s);
      total++;
      added++;
    }
    if (added > 0) {
      this.emit('samples', { added, total, azimuthDeg: this.currentAzimuthDeg });
      for (const s of touched) this.updateCoverage(s, false);
      this.changed('samples');
    }
    if (limit)
      throw new MagcalError('LIMIT_EXCEEDED', `${limit}: ${countOf(n - added, 'sample')} not added (discard an azimuth or raise the cap)`, {
        accepted: added, rejected: n - added,
      });
    return added;
  }

  /**
   * Emits 'coverage' for a set when enough samples arrived since the last
   * update (or always with `force`), and 'turn' when a turn completed.
   * @param {AzimuthSet} s @param {boolean} force
   */
  updateCoverage(s, force) {
    const seen = this.coverageSeen.get(s.azimuthDeg) || { at: 0, turns: 0, ms: -Infinity };
    const ms = clockMs();
    if (!force && (s.count - seen.at < this.options.coverageEvery || ms - seen.ms < this.options.coverageIntervalMs)) return;
    if (force && s.count === seen.at) return;
    if (s.fit === null) s.refit();
    const c = s.coverage();
    this.coverageSeen.set(s.azimuthDeg, { at: s.count, turns: c.turns, ms });
    this.emit('coverage', c);
    if (c.turns > seen.turns) this.emit('turn', { azimuthDeg: s.azimuthDeg, turns: c.turns });
  }

  /** Brings every azimuth's coverage up to date (end of a stream, azimuth change). */
  flushCoverage() {
    for (const s of this.sets.values()) this.updateCoverage(s, true);
  }

  /**
   * Coverage of every azimuth in list order (computed now, cached per set).
   * @returns {ReturnType<AzimuthSet['coverage']>[]}
   */
  coverage() {
    return this.azimuthsDeg.map((a) => {
      const s = this.set(a);
      if (s.fit === null && s.count > 0) s.refit();
      return s.coverage();
    });
  }

  /** The live (running) fit of an azimuth, or null before one succeeded. @param {number} az */
  liveFit(az) {
    return this.set(az).fit;
  }

  /** Copies of an azimuth's raw samples. @param {number} az */
  samples(az) {
    const s = this.set(az);
    return { azimuthDeg: az, x: s.x.view().slice(), y: s.y.view().slice(), t: s.t.view().slice() };
  }

  /** Azimuths without a complete turn (or without the selected turn). */
  missingAzimuths() {
    return this.coverage().filter((c) => c.turns < 1 || c.selectedSamples === 0).map((c) => c.azimuthDeg);
  }

  /** The selected samples of every azimuth, ready for magcal.calibrate(). */
  selectedSets() {
    const missing = this.missingAzimuths();
    if (missing.length) {
      const detail = missing.map((a) => `${a}° (${countOf(this.set(a).count, 'sample')}, ${this.set(a).coverage().coveredDeg.toFixed(0)}° covered)`);
      throw new MagcalError('INSUFFICIENT_COVERAGE',
        `no complete turn yet at ${missing.length === 1 ? 'azimuth' : 'azimuths'} ${detail.join(', ')}; roll the carrier a full turn there first`,
        { missingAzimuths: missing });
    }
    return this.azimuthsDeg.map((a) => ({ azimuthDeg: a, .../** @type {{x: Float64Array, y: Float64Array}} */ (this.set(a).selected()) }));
  }

  /**
   * Calibrates from every azimuth's selected samples. Throws
   * INSUFFICIENT_COVERAGE naming the azimuths without a complete turn.
   * @param {import('../../index.d.ts').CalibrateOptions} [options] over options.calibrateOptions
   */
  calibrate(options) {
    const sets = this.selectedSets();
    const cal = this.magcal.calibrate(sets, { ...this.options.calibrateOptions, ...(options || {}) });
    this.calibration = cal;
    this.changed('calibrated');
    this.calibrationRevision = this.revision;
    this.emit('calibrated', { calibration: cal });
    return cal;
  }

  /** Remembers the column layout a stream announced (header names, delimiter). */
  setSourceFormat(/** @type {{header: string[], delimiter: string} | null} */ format) {
    this.sourceFormat = format;
    this.changed('source-format');
  }

  /** FNV-1a of every sample (azimuth, x, y, t bytes), as 8 hex digits. */
  checksum() {
    let h = 0x811c9dc5;
    for (const a of this.azimuthsDeg) {
      const s = this.set(a);
      h = fnv1a([new Float64Array([a]), s.x.view(), s.y.view(), s.t.view()], h);
    }
    return h.toString(16).padStart(8, '0');
  }

  /** The versioned "magcal.session" v1 document (JSON.stringify(session) works). */
  toJSON() {
    return sessionToJSON(this);
  }

  /**
   * Reads a document written by toJSON() (text or parsed); SCHEMA_ERROR
   * naming the field when it is not a valid v1 session.
   * @param {import('../../index.d.ts').Magcal} magcal
   * @param {string | object} json
   */
  static fromJSON(magcal, json) {
    return sessionFromJSON(CaptureSession, magcal, json);
  }

  /**
   * fromJSON in steps: awaits `pause()` (default: a macrotask) after each
   * azimuth, so a page restoring millions of samples stays responsive. The
   * document's columns may be Float64Arrays instead of base64 text (the
   * binary form a page keeps in IndexedDB).
   * @param {import('../../index.d.ts').Magcal} magcal
   * @param {string | object} json
   * @param {() => Promise<unknown>} [pause]
   */
  static fromJSONAsync(magcal, json, pause = () => new Promise((r) => setTimeout(r, 0))) {
    return sessionFromJSONAsync(CaptureSession, magcal, json, pause);
  }

  /** Frees the live fits' wasm memory; the session is unusable afterwards. */
  close() {
    for (const s of this.sets.values()) s.close();
  }

  /** `using session = ...`: close() at the end of the scope. */
  [disposeSymbol]() {
    this.close();
  }
}
