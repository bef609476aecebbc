/**
 * The samples captured at one azimuth and the running ellipse fit over them.
 * Storage grows by doubling so appending is amortised O(1) and a sample is
 * never copied through a JS array (bit-exact doubles end to end).
 * @module magcal/capture/azimuth-set
 */
import { disposeSymbol } from '../dispose.js';

/** Smallest sample count the live fit is tried on (a conic has 5 unknowns). */
const MIN_FIT_SAMPLES = 6;

/** Growable column of doubles. */
export class Column {
  /** @param {number} [capacity] */
  constructor(capacity = 256) {
    this.data = new Float64Array(capacity);
    this.length = 0;
  }

  /** @param {number} n */
  reserve(n) {
    if (n <= this.data.length) return;
    let cap = this.data.length || 256;
    while (cap < n) cap *= 2;
    const next = new Float64Array(cap);
    next.set(this.data.subarray(0, this.length));
    this.data = next;
  }

  /** @param {number} v */
  push(v) {
    if (this.length === this.data.length) this.reserve(this.length + 1);
    this.data[this.length++] = v;
  }

  /** A view of the used part; valid until the next push. */
  view() {
    return this.data.subarray(0, this.length);
  }

  clear() {
    this.length = 0;
  }
}

/**
 * One azimuth of a capture session: raw samples (x, y, timestamp), the turn
 * selection, and a constant-time-per-sample live fit (moments in wasm).
 */
export class AzimuthSet {
  /**
   * @param {import('../../index.d.ts').Magcal} magcal
   * @param {number} azimuthDeg
   * @param {{refitEvery: number, liveFitMethod: string}} options
   */
  constructor(magcal, azimuthDeg, options) {
    this.magcal = magcal;
    this.azimuthDeg = azimuthDeg;
    this.options = options;
    this.x = new Column();
    this.y = new Column();
    this.t = new Column();
    /** 'all' or the 0-based index of the complete turn used by calibrate(). */
    this.selection = /** @type {'all' | number} */ ('all');
    /** @type {import('../../index.d.ts').EllipseFit | null} */
    this.fit = null;
    this.fitError = /** @type {string | null} */ (null);
    this.refits = 0;
    this.refitAttempts = 0;
    this.live = magcal.createLiveFit();
    /**
     * Bumped whenever samples are removed (clear): while it and `count` are
     * what a store wrote, the stored samples are a prefix of these (the
     * page's IndexedDB save writes only what was appended since).
     */
    this.epoch = 0;
    /** Coverage cached for `coverageAt` samples (recomputed lazily). */
    this.coverageAt = -1;
    /** @type {ReturnType<AzimuthSet['computeCoverage']> | null} */
    this.coverageCache = null;
  }

  get count() {
    return this.x.length;
  }

  /**
   * Appends one sample and refits every `refitEvery` samples: the fit is
   * what turn detection measures phase around, so it must follow the data.
   * @param {number} x @param {number} y @param {number} t
   */
  push(x, y, t) {
    this.x.push(x);
    this.y.push(y);
    this.t.push(t);
    this.live.addPoint(x, y);
    const n = this.x.length;
    if (n >= MIN_FIT_SAMPLES && n % this.options.refitEvery === 0) this.refit();
  }

  /** Refits from the accumulated moments; keeps the last good fit on failure. */
  refit() {
    this.refitAttempts++;
    try {
      this.fit = this.live.fit({ method: /** @type {any} */ (this.options.liveFitMethod) });
      this.fitError = null;
      this.refits++;
    } catch (e) {
      // A short arc fits a hyperbola or nothing: normal at the start of a turn.
      this.fitError = /** @type {Error} */ (e).message;
    }
  }

  /** Rebuilds the live fit from the stored samples (after a restore). */
  rebuild() {
    const steps = this.rebuildSteps(Infinity);
    while (!steps.next().done);
  }

  /**
   * rebuild() in steps of `chunk` samples (a yield after each), so a caller
   * can pause between them: 400,000 samples into the moments were a task of
   * about 40 ms.
   * @param {number} [chunk]
   */
  *rebuildSteps(chunk = 100_000) {
    // The moments are summed in the core's session_fit_chunk (100,000), so
    // that a restored set's live fit is the one the CLIs fit to the file.
    this.live.clear();
    const x = this.x.view();
    const y = this.y.view();
    for (let i = 0; i < x.length; i += chunk) {
      this.live.add({ x: x.subarray(i, i + chunk), y: y.subarray(i, i + chunk) });
      if (i + chunk < x.length) yield;
    }
    this.fit = null;
    if (this.count >= MIN_FIT_SAMPLES) this.refit();
    this.coverageAt = -1;
  }

  clear() {
    this.epoch++;
    this.x.clear();
    this.y.clear();
    this.t.clear();
    this.live.clear();
    this.fit = null;
    this.fitError = null;
    this.selection = 'all';
    this.coverageAt = -1;
  }

  /** Points for the core's coverage functions (views, no copy). */
  points() {
    return { x: this.x.view(), y: this.y.view() };
  }

  /**
   * Coverage of all samples around the current fit: O(n) in wasm, so the
   * session throttles it; cached until a sample arrives.
   */
  coverage() {
    if (this.coverageAt !== this.count || !this.coverageCache) {
      this.coverageCache = this.computeCoverage();
      this.coverageAt = this.count;
    }
    return this.coverageCache;
  }

  /** Coverage before a fit: nothing covered. */
  baseCoverage() {
    return {
      azimuthDeg: this.azimuthDeg, samples: this.count, coveredDeg: 0, largestGapDeg: 360, gapStartDeg: 0,
      sweptDeg: 0, turns: 0, turnStarts: /** @type {number[]} */ ([]), centre: /** @type {[number, number] | null} */ (null),
      selection: this.selection, selectedSamples: 0,
    };
  }

  computeCoverage() {
    const base = this.baseCoverage();
    if (!this.fit || this.count < MIN_FIT_SAMPLES) return base;
    const pts = this.points();
    return this.coverageOf(base, this.magcal.coverage(pts, this.fit), this.magcal.turnStarts(pts, this.fit));
  }

  /**
   * Caches the coverage from magcal.coverage() and turnStarts() of these
   * samples around this.fit computed elsewhere (a worker with its own wasm:
   * the same functions, the same result), for the current count.
   * @param {ReturnType<import('../../index.d.ts').Magcal['coverage']>} c
   * @param {number[]} starts
   */
  useCoverage(c, starts) {
    if (!this.fit || this.count < MIN_FIT_SAMPLES) return;
    this.coverageCache = this.coverageOf(this.baseCoverage(), c, starts);
    this.coverageAt = this.count;
  }

  /** @param {any} base @param {any} c @param {number[]} starts */
  coverageOf(base, c, starts) {
    const fit = /** @type {import('../../index.d.ts').EllipseFit} */ (this.fit);
    const r = { ...base, ...c, turnStarts: starts, centre: fit.centre };
    const range = this.selectedRange(r.turns, starts);
    r.selectedSamples = range ? range[1] - range[0] : 0;
    return r;
  }

  /**
   * Sample index range [first, end) that calibrate() uses, or null when the
   * selected turn does not exist (yet). The core's selected_range
   * (core/include/magcal/turn_selection.hpp) is the same rule, which both
   * CLIs apply to a session file (cli/session_input.cpp). It stays written
   * here too because the page applies it on every coverage update of a live
   * capture, to the coverage and turn starts it already holds (measured on
   * the page or in its session worker): three comparisons, not worth a call
   * into the main module. js/test/session-selection.test.mjs checks that a
   * session's selected samples here are the CLI's.
   * @param {number} turns complete turns
   * @param {number[]} starts turn start indices
   * @returns {[number, number] | null}
   */
  selectedRange(turns, starts) {
    if (this.selection === 'all') return [0, this.count];
    const k = this.selection;
    if (k >= turns || k >= starts.length) return null;
    return [starts[k], k + 1 < starts.length ? starts[k + 1] : this.count];
  }

  /** The selected samples as copies, for calibrate(). */
  selected() {
    const cov = this.coverage();
    const range = this.selectedRange(cov.turns, cov.turnStarts);
    if (!range) return null;
    return { x: this.x.view().slice(range[0], range[1]), y: this.y.view().slice(range[0], range[1]) };
  }

  close() {
    this.live.close();
  }

  [disposeSymbol]() {
    this.close();
  }
}
