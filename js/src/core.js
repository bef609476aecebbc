/**
 * The idiomatic API over one loaded wasm module: checked inputs in, plain
 * objects and owned typed arrays out, MagcalError on failure. Each member
 * is a step here; the larger ones have their own files.
 * @module magcal/core
 */
import { STATUS_NAMES, check, invalid } from './errors.js';
import { limit, mergeOptions, normaliseSets, toPoints } from './validate.js';
import { createStreamParser, groupSets } from './parser.js';
import { simulateWith } from './simulate.js';
import { verifyWith } from './verify.js';
import { guarded } from './guarded.js';
import { unpackFit } from './fit-result.js';
import { checkCalibration, checkEllipse, checkLineCounts } from './calibration-input.js';
import { applyCalibration } from './apply.js';
import { createTracker } from './tracker.js';
import { createLiveFit } from './live-fit.js';
import { onDemandModule } from './on-demand.js';
import { calibrateManyWith } from './batch.js';

/**
 * calibrate()'s options over a preset's defaults: only the options the
 * caller gave replace the preset's.
 * @param {any} options
 * @param {{default: object, document: object}} presets the core's defaults per preset
 */
function calibrationOptions(options, presets) {
  const defaults = presets.default;
  const o = mergeOptions(options, { preset: 'default', ...defaults }, 'options');
  if (o.preset !== 'default' && o.preset !== 'document') invalid(`options.preset must be 'default' or 'document', got '${o.preset}'`);
  const merged = { ...(o.preset === 'document' ? presets.document : defaults) };
  for (const k of Object.keys(defaults)) if (options && options[k] !== undefined) merged[k] = o[k];
  // Choice names are checked by the core (choice_from_name), with its message.
  if (!Number.isInteger(merged.maxIterations)) invalid(`options.maxIterations must be an integer, got ${merged.maxIterations}`);
  return merged;
}

/**
 * The API's members that make, check and apply a calibration.
 * @param {any} mod the Embind module
 * @param {(fn: () => any) => any} call the instance's guarded call
 * @param {{default: object, document: object}} presets the core's defaults per preset
 */
function calibrationMembers(mod, call, presets) {
  /** One unit's arguments of the calibrateMany binding, checked as calibrate() checks them. */
  function captureArgs(sets, options, input) {
    const opts = calibrationOptions(options, presets);
    const { xy, counts, azimuths, meta } = normaliseSets(sets);
    const lines = input == null ? null : checkLineCounts(input);
    return { xy, counts, azimuths, options: opts, input: lines, meta };
  }
  /** The core's calibrate_many over the units' arguments: one status object per unit, in order. */
  const runMany = (args) => call(() => mod.calibrateMany(args));
  /** Multi-azimuth calibration; sets = [{azimuthDeg, x, y}] or {xy, counts, azimuthsDeg}: a batch of one. */
  function calibrate(sets, options, input) {
    return check(runMany([captureArgs(sets, options, input)])[0]).calibration;
  }
  return {
    /** The core's default options, or the document's configuration ('document'). */
    defaultOptions(preset = 'default') {
      if (preset !== 'default' && preset !== 'document') invalid(`preset must be 'default' or 'document', got '${preset}'`);
      return { ...(preset === 'document' ? presets.document : presets.default) };
    },

    calibrate,

    /**
     * Many units, each calibrated as calibrate() would: [{unit, sets,
     * options?, input?}] -> [{unit, status, code, message, calibration}],
     * a unit that fails being its own result (js/src/batch.js); one call
     * of the core's calibrate_many (the wasm build runs one job).
     */
    calibrateMany(units, options) {
      return calibrateManyWith(captureArgs, runMany, units, options);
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
      return applyCalibration(mod, call, calibration, x, y, options);
    },

    /** Throws unless the calibration passes the core's rule (magcal::validate). */
    validateCalibration(calibration) {
      checkCalibration(mod, calibration);
    },
  };
}

/**
 * The API's members over the module loaded on demand (verify, simulate).
 * @param {any} mod the Embind module (for the calibration's check)
 * @param {ReturnType<typeof onDemandModule>} sim
 */
function onDemandMembers(mod, sim) {
  return {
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
      return verifyWith(sim.require('verify()'), sim.call, checkCalibration(mod, calibration), samples, reference, options);
    },

    /** verify() and the core's text report or JSON of `magcal verify` (`text`), for the CLI. */
    verifyReport(calibration, samples, reference, options, format, input, referenceName) {
      if (!calibration || typeof calibration !== 'object') invalid('verify needs a calibration (K, b)');
      return verifyWith(sim.require('verify()'), sim.call, checkCalibration(mod, calibration), samples, reference, options, format, input, referenceName);
    },

    /**
     * The core's seeded simulator with ground truth. Its code is a second
     * module: loadSimulator() must have resolved first (or createMagcal()
     * was given {simulator: 'atStart'}).
     */
    simulate(options) {
      return simulateWith(sim.require('the simulator'), sim.call, options);
    },

    /** Loads the simulator's module (once; later calls resolve at once). */
    loadSimulator() {
      return sim.load();
    },
  };
}

/**
 * The API's members on ellipses: fits, coverage, turns, the live fit.
 * @param {any} mod the Embind module
 * @param {(fn: () => any) => any} call the instance's guarded call
 */
function geometryMembers(mod, call) {
  return {
    /** Fits one ellipse to interleaved or {x, y} points (options.method, default 'geometric'). */
    fitEllipse(points, options) {
      const o = mergeOptions(options, { method: 'geometric' }, 'options');
      const xy = toPoints(points, 'points');
      limit(xy.length / 2);
      return unpackFit(call(() => mod.fitEllipse(xy, o.method)));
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

    /** Moments accumulator for O(1) refits while a capture grows; close() frees it. */
    createLiveFit() {
      return createLiveFit(mod, call);
    },
  };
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
  const call = (/** @type {() => any} */ fn) => guarded(state, fn);
  const sim = onDemandModule(loadSim);
  const names = mod.enumNames();
  const presets = { default: mod.defaultOptions('default'), document: mod.defaultOptions('document') };
  const trackerDefaults = mod.defaultTrackerOptions();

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
    ...calibrationMembers(mod, call, presets),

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
      return createTracker(mod, call, trackerDefaults, calibration, options);
    },

    /** Incremental text parser: feed Uint8Array chunks, get sample columns. */
    createStreamParser(options) {
      return createStreamParser(mod, call, options);
    },

    /** True once the simulator's module is loaded (simulate() works). */
    get simulatorLoaded() {
      return sim.loaded;
    },
    ...onDemandMembers(mod, sim),
    ...geometryMembers(mod, call),
  };
  return api;
}

