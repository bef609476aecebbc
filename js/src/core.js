/**
 * The idiomatic API over one loaded wasm module: checked inputs in, plain
 * objects and owned typed arrays out, MagcalError on failure.
 * @module magcal/core
 */
import { MagcalError, STATUS_NAMES, check, invalid } from './errors.js';
import { limit, mergeOptions, normaliseSets, toFinite, toPoints } from './validate.js';
import { createStreamParser } from './parser.js';
import { simulateWith } from './simulate.js';

/**
 * Wraps every binding call: a wasm trap (out of memory past the heap cap, or
 * a bug) leaves the module unusable, so it is reported once as a MagcalError
 * and the instance is marked broken; createMagcal() then loads a fresh one.
 * @param {{broken: boolean}} state
 * @param {() => any} fn
 */
function guarded(state, fn) {
  if (state.broken) throw new MagcalError('INTERNAL', 'this magcal instance aborted earlier; call createMagcal() again');
  try {
    return fn();
  } catch (e) {
    if (e instanceof MagcalError) throw e;
    if (e instanceof WebAssembly.RuntimeError || /abort/i.test(String(e && e.message))) {
      state.broken = true;
      const oom = /memory|OOM|alloc/i.test(String(e.message));
      throw new MagcalError(oom ? 'OUT_OF_MEMORY' : 'INTERNAL', `wasm module aborted: ${e.message}`);
    }
    throw e;
  }
}

/**
 * @param {any} K @param {string} name
 * @returns {number[][]}
 */
function checkMat2(K, name) {
  if (!Array.isArray(K) || K.length !== 2) invalid(`${name} must be [[k11, k12], [k21, k22]]`);
  return K.map((row, r) => {
    if (!Array.isArray(row) || row.length !== 2) invalid(`${name}[${r}] must be an array of 2 numbers`);
    return row.map((v, c) => toFinite(v, `${name}[${r}][${c}]`));
  });
}

/**
 * @param {any} v @param {string} name
 * @returns {number[]}
 */
function checkVec2(v, name) {
  if (!Array.isArray(v) || v.length !== 2) invalid(`${name} must be an array of 2 numbers`);
  return v.map((e, i) => toFinite(e, `${name}[${i}]`));
}

/**
 * @param {any} e @param {string} name
 */
function checkEllipse(e, name) {
  if (e === null || typeof e !== 'object') invalid(`${name} must be an ellipse (a fitEllipse() result)`);
  return {
    centre: checkVec2(e.centre, `${name}.centre`),
    semiMajor: toFinite(e.semiMajor, `${name}.semiMajor`),
    semiMinor: toFinite(e.semiMinor, `${name}.semiMinor`),
    angleDeg: toFinite(e.angleDeg, `${name}.angleDeg`),
  };
}

/**
 * Builds the API object over a loaded module (see index.d.ts for the docs
 * of each member).
 * @param {any} mod the Embind module
 */
export function makeApi(mod) {
  const state = { broken: false };
  const call = (fn) => guarded(state, fn);
  const names = mod.enumNames();
  const defaults = mod.defaultOptions('default');
  const documentDefaults = mod.defaultOptions('document');
  const calOptionDefaults = { preset: 'default', ...defaults };

  function calibrationOptions(options) {
    const o = mergeOptions(options, calOptionDefaults, 'options');
    if (o.preset !== 'default' && o.preset !== 'document') invalid(`options.preset must be 'default' or 'document', got '${o.preset}'`);
    const base = o.preset === 'document' ? documentDefaults : defaults;
    const merged = { ...base };
    for (const k of Object.keys(defaults)) if (options && options[k] !== undefined) merged[k] = o[k];
    for (const k of ['method', 'fit', 'kForm', 'radius', 'bias'])
      if (!names[k].includes(merged[k])) invalid(`options.${k} must be one of ${names[k].join(', ')}, got '${merged[k]}'`);
    if (!Number.isInteger(merged.maxIterations)) invalid(`options.maxIterations must be an integer, got ${merged.maxIterations}`);
    return merged;
  }

  const api = {
    /** True once the module trapped; createMagcal() then loads a new one. */
    get aborted() {
      return state.broken;
    },
    /** @type {readonly string[]} */
    statusNames: STATUS_NAMES,
    /** Option names the core accepts, per enum option. */
    optionNames: names,

    /** The core's default options, or the document's configuration ('document'). */
    defaultOptions(preset = 'default') {
      if (preset !== 'default' && preset !== 'document') invalid(`preset must be 'default' or 'document', got '${preset}'`);
      return { ...(preset === 'document' ? documentDefaults : defaults) };
    },

    /** Fits one ellipse to interleaved or {x, y} points (options.method, default 'geometric'). */
    fitEllipse(points, options) {
      const o = mergeOptions(options, { method: 'geometric' }, 'options');
      if (!names.fit.includes(o.method)) invalid(`options.method must be one of ${names.fit.join(', ')}, got '${o.method}'`);
      const xy = toPoints(points, 'points');
      limit(xy.length / 2);
      return check(call(() => mod.fitEllipse(xy, o.method))).fit;
    },

    /** Multi-azimuth calibration; sets = [{azimuthDeg, x, y}] or {xy, counts, azimuthsDeg}. */
    calibrate(sets, options) {
      const opts = calibrationOptions(options);
      const { xy, counts, azimuths } = normaliseSets(sets);
      return check(call(() => mod.calibrate(xy, counts, azimuths, opts))).calibration;
    },

    /** h = K (h_m - b) and roll in degrees, as owned Float64Arrays. */
    apply(calibration, x, y, options) {
      if (calibration === null || typeof calibration !== 'object') invalid('calibration must be an object with K and b');
      const o = mergeOptions(options, { headingDeg: NaN }, 'options');
      const off = calibration.azimuthOffset;
      const cal = {
        K: checkMat2(calibration.K, 'calibration.K'),
        b: checkVec2(calibration.b, 'calibration.b'),
        azimuthOffset: off == null ? null : { m: checkVec2(off.m, 'calibration.azimuthOffset.m'), n: checkVec2(off.n, 'calibration.azimuthOffset.n') },
      };
      const xy = toPoints({ x, y }, 'samples');
      limit(xy.length / 2);
      const r = check(call(() => mod.apply(cal, xy, o.headingDeg)));
      return { x: r.x, y: r.y, rollDeg: r.rollDeg };
    },

    /** The core's seeded simulator with ground truth. */
    simulate(options) {
      return simulateWith(mod, call, options);
    },

    /** Arc of a turn the points cover around `ellipse`. */
    coverage(points, ellipse) {
      const e = checkEllipse(ellipse, 'ellipse');
      const xy = toPoints(points, 'points');
      limit(xy.length / 2);
      return check(call(() => mod.coverage(xy, e))).coverage;
    },

    /** Sample indices where complete turns start (the first is 0). */
    turnStarts(points, ellipse) {
      const e = checkEllipse(ellipse, 'ellipse');
      const xy = toPoints(points, 'points');
      limit(xy.length / 2);
      return Array.from(check(call(() => mod.turnStarts(xy, e))).starts);
    },

    /** Incremental text parser: feed Uint8Array chunks, get sample columns. */
    createStreamParser(options) {
      return createStreamParser(mod, call, options);
    },

    /** Moments accumulator for O(1) refits while a capture grows; close() frees it. */
    createLiveFit() {
      const m = call(() => new mod.MomentsFit());
      let closed = false;
      const alive = () => {
        if (closed) invalid('this live fit was closed');
      };
      return {
        add(points) {
          alive();
          const xy = toPoints(points, 'points');
          call(() => m.add(xy));
        },
        addPoint(x, y) {
          alive();
          call(() => m.addPoint(toFinite(x, 'x'), toFinite(y, 'y')));
        },
        get count() {
          alive();
          return m.count();
        },
        fit(options) {
          alive();
          const o = mergeOptions(options, { method: 'taubin' }, 'options');
          return check(call(() => m.fit(String(o.method)))).fit;
        },
        clear() {
          alive();
          m.clear();
        },
        close() {
          if (!closed) m.delete();
          closed = true;
        },
      };
    },
  };
  return api;
}

