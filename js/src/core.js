/**
 * The idiomatic API over one loaded wasm module: checked inputs in, plain
 * objects and owned typed arrays out, MagcalError on failure.
 * @module magcal/core
 */
import { MagcalError, STATUS_NAMES, check, invalid } from './errors.js';
import { limit, mergeOptions, normaliseSets, toF64, toFinite, toPoints } from './validate.js';
import { createStreamParser, groupSets } from './parser.js';
import { simulateWith } from './simulate.js';
import { verifyWith } from './verify.js';
import { own, release } from './dispose.js';
import { calibrateManyWith } from './batch.js';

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
 * A fit as the binding packs it (wasm/bind_fit.cpp fit_packed): one
 * Float64Array on success, a {status, code, message} object on failure.
 * @param {any} r
 */
function unpackFit(r) {
  if (!(r instanceof Float64Array)) return check(r).fit;
  return {
    centre: [r[0], r[1]],
    Q: [[r[2], r[3]], [r[4], r[5]]],
    semiMajor: r[6],
    semiMinor: r[7],
    angleDeg: r[8],
    meanRadius: r[9],
    conic: { A: r[10], B: r[11], C: r[12], D: r[13], E: r[14], F: r[15] },
    used: r[16],
    rmsAlgebraic: r[17],
    rmsGeometric: r[18],
    iterations: r[19],
  };
}

/**
 * A roll correction's shape (null or {order, constantDeg, sinDeg, cosDeg},
 * each list `order` numbers); its values are the core's to check.
 * @param {any} c
 */
function checkCorrection(c) {
  if (c == null) return null;
  if (typeof c !== 'object') invalid('calibration.correction must be null or {order, constantDeg, sinDeg, cosDeg}');
  if (!Number.isInteger(c.order) || c.order < 0) invalid(`calibration.correction.order must be a whole number >= 0, got ${c.order}`);
  const list = (/** @type {any} */ v, /** @type {string} */ name) => {
    if (!Array.isArray(v) || v.length !== c.order || !v.every((x) => typeof x === 'number'))
      invalid(`calibration.correction.${name} must be an array of ${c.order} numbers`);
    return v.slice();
  };
  if (typeof c.constantDeg !== 'number') invalid('calibration.correction.constantDeg must be a number');
  return { order: c.order, constantDeg: c.constantDeg, sinDeg: list(c.sinDeg, 'sinDeg'), cosDeg: list(c.cosDeg, 'cosDeg') };
}

/**
 * The calibration as the bindings read it: its shape checked here, its
 * values by the core's rule (magcal::validate: finite, within the sample
 * limit, K well conditioned), the same rule the C API and the JSON reader apply.
 * @param {any} mod the Embind module
 * @param {any} calibration
 */
function checkCalibration(mod, calibration) {
  if (calibration === null || typeof calibration !== 'object') invalid('calibration must be an object with K and b');
  const off = calibration.azimuthOffset;
  const cal = {
    K: checkMat2(calibration.K, 'calibration.K'),
    b: checkVec2(calibration.b, 'calibration.b'),
    azimuthOffset: off == null ? null : { m: checkVec2(off.m, 'calibration.azimuthOffset.m'), n: checkVec2(off.n, 'calibration.azimuthOffset.n') },
    correction: checkCorrection(calibration.correction),
  };
  check(mod.validateCalibration(cal));
  return cal;
}

/**
 * A parser's line counts (StreamParser.counts), checked.
 * @param {any} input
 */
function checkLineCounts(input) {
  if (input === null || typeof input !== 'object') invalid('input must be the parser\'s counts {lines, samples, skipped, unselected, header, rejected}');
  const out = {};
  // unselected (lines outside the row or time selection) may be absent: 0.
  for (const k of ['lines', 'samples', 'skipped', 'unselected', 'header', 'rejected']) {
    const v = k === 'unselected' && input[k] === undefined ? 0 : input[k];
    if (!Number.isSafeInteger(v) || v < 0) invalid(`input.${k} must be a non-negative integer, got ${v}`);
    out[k] = v;
  }
  if (out.samples + out.skipped + out.unselected + out.header + out.rejected !== out.lines)
    invalid(`input counts do not add up: ${out.samples} + ${out.skipped} + ${out.unselected} + ${out.header} + ${out.rejected} != ${out.lines} lines`);
  // How the lines were read, as the parser reports it; the core takes its
  // own format names and reads anything else as "not known".
  if (input.format != null) {
    if (typeof input.format !== 'string') invalid(`input.format must be a format name or null, got ${typeof input.format}`);
    out.format = input.format;
  }
  return out;
}

/**
 * Builds the API object over a loaded module (see index.d.ts for the docs
 * of each member).
 * @param {any} mod the Embind module
 * @param {() => Promise<any>} [loadSim] loads the simulator's module (a
 *   second wasm, loaded on demand: a page that never simulates does not
 *   download it)
 */
export function makeApi(mod, loadSim) {
  const state = { broken: false };
  const call = (fn) => guarded(state, fn);
  /** The simulator's module once loaded, its trap state, and the load under way. */
  let sim = null;
  let simState = { broken: false };
  /** @type {Promise<void> | null} */
  let simLoading = null;
  /** The module loaded on demand (simulator, verify), or the reason it is not there. @param {string} what */
  const onDemand = (what) => {
    if (!sim)
      throw new MagcalError('INVALID_ARGUMENT', loadSim
        ? `${what} is in the module loaded on demand, which is not loaded yet: await magcal.loadSimulator() first (or createMagcal({ simulator: 'atStart' }))`
        : `${what} is not available in this instance (a worker loads the main module only)`);
    return sim;
  };
  const simCall = (fn) => {
    try {
      return guarded(simState, fn);
    } finally {
      // A trap leaves only the simulator's module unusable: the next
      // loadSimulator() loads a fresh one.
      if (simState.broken) {
        sim = null;
        simLoading = null;
        simState = { broken: false };
      }
    }
  };
  const names = mod.enumNames();
  const defaults = mod.defaultOptions('default');
  const documentDefaults = mod.defaultOptions('document');
  const calOptionDefaults = { preset: 'default', ...defaults };
  const trackerDefaults = mod.defaultTrackerOptions();

  function calibrationOptions(options) {
    const o = mergeOptions(options, calOptionDefaults, 'options');
    if (o.preset !== 'default' && o.preset !== 'document') invalid(`options.preset must be 'default' or 'document', got '${o.preset}'`);
    const base = o.preset === 'document' ? documentDefaults : defaults;
    const merged = { ...base };
    for (const k of Object.keys(defaults)) if (options && options[k] !== undefined) merged[k] = o[k];
    // Choice names are checked by the core (choice_from_name), with its message.
    if (!Number.isInteger(merged.maxIterations)) invalid(`options.maxIterations must be an integer, got ${merged.maxIterations}`);
    return merged;
  }

  const api = {
    /** True once the module trapped; createMagcal() then loads a new one. */
    get aborted() {
      return state.broken;
    },
    /** Bytes of wasm memory this instance holds (it grows on demand and never shrinks). */
    get heapBytes() {
      return mod.HEAP8.buffer.byteLength;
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
      const xy = toPoints(points, 'points');
      limit(xy.length / 2);
      return unpackFit(call(() => mod.fitEllipse(xy, o.method)));
    },

    /** Multi-azimuth calibration; sets = [{azimuthDeg, x, y}] or {xy, counts, azimuthsDeg}. */
    calibrate(sets, options, input) {
      const opts = calibrationOptions(options);
      const { xy, counts, azimuths, meta } = normaliseSets(sets);
      const lines = input == null ? null : checkLineCounts(input);
      return check(call(() => mod.calibrate(xy, counts, azimuths, opts, lines, meta))).calibration;
    },

    /**
     * Many units, each calibrated as calibrate() would: [{unit, sets,
     * options?, input?}] -> [{unit, status, code, message, calibration}],
     * a unit that fails being its own result (js/src/batch.js).
     */
    calibrateMany(units, options) {
      return calibrateManyWith((sets, o, input) => api.calibrate(sets, o, input), units, options);
    },

    /**
     * Batches into one set per azimuth or azimuth label, in order of first
     * appearance (the core's SetGrouper: the CLI's grouping); `labels`, the
     * parser's labels, name the labelled sets. The result goes to calibrate().
     */
    groupByAzimuth(batches, labels = []) {
      return groupSets(mod, call, batches, false, labels);
    },

    /** Batches of an unlabelled log into one set per complete roll turn (the core's split_turns). */
    splitTurns(batches) {
      return groupSets(mod, call, batches, true);
    },

    /**
     * h = K (h_m - b) and roll in degrees, as owned Float64Arrays; with
     * options.out = {x, y, rollDeg} (Float64Arrays of at least n) written
     * there instead (no fresh arrays: reuse them across blocks).
     */
    apply(calibration, x, y, options) {
      const cal = checkCalibration(mod, calibration);
      const hasOut = options !== null && typeof options === 'object' && !Array.isArray(options) && options.out !== undefined;
      const o = mergeOptions(hasOut ? { ...options, out: undefined } : options, { headingDeg: NaN }, 'options');
      // x and y cross as they are (no interleaving in JS) and the result as
      // one array [x..., y..., roll...]: one copy out instead of three.
      const xs = toF64(x, 'samples.x'), ys = toF64(y, 'samples.y');
      if (xs.length !== ys.length) throw new MagcalError('SIZE_MISMATCH', `samples: x has ${xs.length} values, y has ${ys.length}`);
      limit(xs.length);
      const n = xs.length;
      if (hasOut) {
        const out = options.out;
        if (out === null || typeof out !== 'object') invalid('options.out must be {x, y, rollDeg} (Float64Arrays)');
        for (const k of ['x', 'y', 'rollDeg'])
          if (!(out[k] instanceof Float64Array) || out[k].length < n) invalid(`options.out.${k} must be a Float64Array of at least ${n} values`);
        const r = call(() => mod.apply(cal, xs, ys, o.headingDeg, out));
        if (r !== undefined) check(r);
        return out;
      }
      const r = call(() => mod.apply(cal, xs, ys, o.headingDeg, undefined));
      if (!(r instanceof Float64Array)) check(r);
      return { x: r.subarray(0, n), y: r.subarray(n, 2 * n), rollDeg: r.subarray(2 * n, 3 * n) };
    },

    /**
     * Verifies a calibration against a reference angle (magcal::verify):
     * error = wrap(calibrated roll - (referenceScale * reference +
     * referenceOffsetDeg)) in (-180, 180] degrees, per azimuth and overall
     * (mean offset; RMS and max after the zero, and raw), the deviation card,
     * the deviation coefficients and, with samples.t, the reference's lag
     * (lag.lag in t's units, its standardError, lag.removed: the errors with
     * the lag removed). Fields: docs/usage.md ("magcal verify"). Its code
     * is in the module loaded on demand, with the simulator's.
     */
    verify(calibration, samples, reference, options) {
      if (!calibration || typeof calibration !== 'object') invalid('verify needs a calibration (K, b)');
      return verifyWith(onDemand('verify()'), simCall, checkCalibration(mod, calibration), samples, reference, options);
    },

    /** verify() and the core's text report or JSON of `magcal verify` (`text`), for the CLI. */
    verifyReport(calibration, samples, reference, options, format, input, referenceName) {
      if (!calibration || typeof calibration !== 'object') invalid('verify needs a calibration (K, b)');
      return verifyWith(onDemand('verify()'), simCall, checkCalibration(mod, calibration), samples, reference, options, format, input, referenceName);
    },

    /**
     * The core's seeded simulator with ground truth. Its code is a second
     * module: loadSimulator() must have resolved first (or createMagcal()
     * was given {simulator: 'atStart'}).
     */
    simulate(options) {
      return simulateWith(onDemand('the simulator'), simCall, options);
    },

    /** True once the simulator's module is loaded (simulate() works). */
    get simulatorLoaded() {
      return sim !== null;
    },

    /** Loads the simulator's module (once; later calls resolve at once). */
    loadSimulator() {
      if (!loadSim) return Promise.reject(new MagcalError('INVALID_ARGUMENT', 'the simulator is not available in this instance (a worker loads the main module only)'));
      if (!simLoading)
        simLoading = loadSim().then(
          (m) => {
            sim = m;
          },
          (e) => {
            simLoading = null;
            // The loaders name the URL and the option (LOAD_FAILED); anything else is wrapped.
            if (e instanceof MagcalError) throw e;
            throw new MagcalError('LOAD_FAILED', `magcal: cannot load the simulator's module (dist/magcal_sim.mjs): ${e && e.message}`);
          },
        );
      return simLoading;
    },

    /** Arc of a turn the points cover around `ellipse`. */
    coverage(points, ellipse) {
      const e = checkEllipse(ellipse, 'ellipse');
      const xy = toPoints(points, 'points');
      limit(xy.length / 2);
      const c = call(() => mod.coverage(xy, e.centre[0], e.centre[1], e.semiMajor, e.semiMinor, e.angleDeg));
      return { coveredDeg: c[0], largestGapDeg: c[1], gapStartDeg: c[2], sweptDeg: c[3], turns: c[4] };
    },

    /** Sample indices where complete turns start (the first is 0). */
    turnStarts(points, ellipse) {
      const e = checkEllipse(ellipse, 'ellipse');
      const xy = toPoints(points, 'points');
      limit(xy.length / 2);
      return Array.from(call(() => mod.turnStarts(xy, e.centre[0], e.centre[1], e.semiMajor, e.semiMinor, e.angleDeg)));
    },

    /** Throws unless the calibration passes the core's rule (magcal::validate). */
    validateCalibration(calibration) {
      checkCalibration(mod, calibration);
    },

    /** The library's limits (magcal/limits.hpp). */
    limits() {
      return { ...mod.limits() };
    },

    /** The tracker's default options (magcal::TrackerOptions). */
    defaultTrackerOptions() {
      return { ...trackerDefaults };
    },

    /**
     * Run-time re-centring tracker over a calibration: push raw samples, get
     * roll angles measured around a centre re-estimated as they come
     * (default: a recursive circle fit; 'window': a windowed circle fit).
     * close() (or `using`) frees it; a forgotten one is freed when collected.
     */
    createTracker(calibration, options) {
      const cal = checkCalibration(mod, calibration);
      const o = mergeOptions(options, trackerDefaults, 'options');
      // Types here (mergeOptions), ranges and combinations in the core, as in every layer.
      check(mod.validateTrackerOptions(o));
      const t = call(() => new mod.Tracker(cal, o));
      let closed = false;
      const alive = () => {
        if (closed) invalid('this tracker was closed');
      };
      const tracker = {
        push(x, y) {
          alive();
          if (typeof x === 'number' && typeof y === 'number') return Float64Array.of(call(() => t.pushOne(x, y)));
          const xs = toF64(x, 'samples.x'), ys = toF64(y, 'samples.y');
          if (xs.length !== ys.length) throw new MagcalError('SIZE_MISMATCH', `samples: x has ${xs.length} values, y has ${ys.length}`);
          limit(xs.length);
          return call(() => t.pushColumns(xs, ys, undefined));
        },
        /** push(x, y) with the rolls written into `out` (a Float64Array of at least n); returns out. */
        pushInto(x, y, out) {
          alive();
          const xs = toF64(x, 'samples.x'), ys = toF64(y, 'samples.y');
          if (xs.length !== ys.length) throw new MagcalError('SIZE_MISMATCH', `samples: x has ${xs.length} values, y has ${ys.length}`);
          limit(xs.length);
          if (!(out instanceof Float64Array) || out.length < xs.length) invalid(`out must be a Float64Array of at least ${xs.length} values`);
          call(() => t.pushColumns(xs, ys, out));
          return out;
        },
        smoothed() {
          alive();
          return call(() => t.smoothed());
        },
        finish() {
          alive();
          return call(() => t.finish());
        },
        get offset() {
          alive();
          return /** @type {[number, number]} */ (call(() => t.offset()));
        },
        get refits() {
          alive();
          return call(() => t.refits());
        },
        reset() {
          alive();
          call(() => t.reset());
        },
        /** Frees the wasm memory now (also `using`, or forgotten: when collected). Idempotent. */
        close() {
          if (!closed) release(tracker, t);
          closed = true;
        },
      };
      return own(tracker, t);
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
      const live = {
        add(points) {
          alive();
          const xy = toPoints(points, 'points');
          call(() => m.add(xy));
        },
        addPoint(x, y) {
          alive();
          call(() => m.addPoint(toFinite(x, 'x'), toFinite(y, 'y')));
        },
        /**
         * Adds the samples one at a time and refits after each, in one call
         * (a live view's per-sample refit for a whole block): columns of n
         * numbers each, NaN where that refit failed (fewer than 5 samples so far).
         */
        addEach(points, options) {
          alive();
          const o = mergeOptions(options, { method: 'taubin' }, 'options');
          const xy = toPoints(points, 'points');
          limit(xy.length / 2);
          const r = call(() => m.addEach(xy, String(o.method)));
          if (!(r instanceof Float64Array)) check(r);
          const n = r.length / 5;
          const cols = { centreX: new Float64Array(n), centreY: new Float64Array(n), semiMajor: new Float64Array(n), semiMinor: new Float64Array(n), angleDeg: new Float64Array(n) };
          for (let i = 0; i < n; i++) {
            cols.centreX[i] = r[5 * i];
            cols.centreY[i] = r[5 * i + 1];
            cols.semiMajor[i] = r[5 * i + 2];
            cols.semiMinor[i] = r[5 * i + 3];
            cols.angleDeg[i] = r[5 * i + 4];
          }
          return cols;
        },
        get count() {
          alive();
          return m.count();
        },
        fit(options) {
          alive();
          const o = mergeOptions(options, { method: 'taubin' }, 'options');
          return unpackFit(call(() => m.fit(String(o.method))));
        },
        clear() {
          alive();
          m.clear();
        },
        /** Frees the wasm memory now (also `using`, or forgotten: when collected). Idempotent. */
        close() {
          if (!closed) release(live, m);
          closed = true;
        },
      };
      return own(live, m);
    },
  };
  return api;
}

