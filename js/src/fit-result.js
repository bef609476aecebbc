/**
 * The binding's packed ellipse fit, as the API's EllipseFit object.
 * @module magcal/fit-result
 */
import { check } from './errors.js';

/**
 * A fit as the binding packs it (wasm/bind_fit.cpp fit_packed): one
 * Float64Array on success, a {status, code, message} object on failure.
 * @param {any} r
 */
export function unpackFit(r) {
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
