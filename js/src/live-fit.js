/**
 * The moments accumulator of the API (Magcal.createLiveFit): O(1) refits
 * while a capture grows, over the binding's MomentsFit; close() frees it.
 * @module magcal/live-fit
 */
import { check, invalid } from './errors.js';
import { limit, mergeOptions, toFinite, toPoints } from './validate.js';
import { unpackFit } from './fit-result.js';
import { own, release } from './dispose.js';

/**
 * The binding's addEach result (5 numbers per sample) as one column per field.
 * @param {Float64Array} r
 */
function fitColumns(r) {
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
}

/**
 * @param {any} mod the Embind module
 * @param {(fn: () => any) => any} call the instance's guarded call
 */
export function createLiveFit(mod, call) {
  const m = call(() => new mod.MomentsFit());
  let closed = false;
  const alive = () => {
    if (closed) invalid('this live fit was closed');
  };
  const live = {
    add(/** @type {any} */ points) {
      alive();
      const xy = toPoints(points, 'points');
      call(() => m.add(xy));
    },
    addPoint(/** @type {any} */ x, /** @type {any} */ y) {
      alive();
      call(() => m.addPoint(toFinite(x, 'x'), toFinite(y, 'y')));
    },
    /**
     * Adds the samples one at a time and refits after each, in one call
     * (a live view's per-sample refit for a whole block): columns of n
     * numbers each, NaN where that refit failed (fewer than 5 samples so far).
     */
    addEach(/** @type {any} */ points, /** @type {any} */ options) {
      alive();
      const o = mergeOptions(options, { method: 'taubin' }, 'options');
      const xy = toPoints(points, 'points');
      limit(xy.length / 2);
      const r = call(() => m.addEach(xy, String(o.method)));
      if (!(r instanceof Float64Array)) check(r);
      return fitColumns(r);
    },
    get count() {
      alive();
      return m.count();
    },
    fit(/** @type {any} */ options) {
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
}
