// Shared by the tests: one wasm instance, small simulated captures, and
// comparisons that name the first differing field.
import assert from 'node:assert/strict';
import { createMagcal } from '../../src/index.node.js';

export const m = await createMagcal({ simulator: 'atStart' });

/** Default 8-azimuth capture (seeded, 360 samples per turn). */
export const sim = m.simulate({ seed: 5 });

/** Bit pattern of a double, so -0/+0 and NaN payloads count as different. */
export const bits = (x) => new BigUint64Array(new Float64Array([x]).buffer)[0];

/** Asserts that a and b are equal to within `rel` relative (numbers), exactly otherwise. */
export function assertClose(a, b, rel, path = '') {
  if (typeof a === 'number' && typeof b === 'number') {
    if (Number.isNaN(a) && Number.isNaN(b)) return;
    const scale = Math.max(Math.abs(a), Math.abs(b));
    assert.ok(Math.abs(a - b) <= rel * scale, `${path}: ${a} vs ${b} (relative ${Math.abs(a - b) / scale})`);
    return;
  }
  if (ArrayBuffer.isView(a)) a = Array.from(a);
  if (ArrayBuffer.isView(b)) b = Array.from(b);
  if (Array.isArray(a) && Array.isArray(b)) {
    assert.equal(a.length, b.length, `${path}: length ${a.length} vs ${b.length}`);
    a.forEach((e, i) => assertClose(e, b[i], rel, `${path}[${i}]`));
    return;
  }
  if (a && b && typeof a === 'object' && typeof b === 'object') {
    assert.deepEqual(Object.keys(a).sort(), Object.keys(b).sort(), `${path}: keys`);
    for (const k of Object.keys(a)) assertClose(a[k], b[k], rel, path ? `${path}.${k}` : k);
    return;
  }
  assert.equal(a, b, path);
}

/** The largest relative difference over all numbers of two structures (for reporting). */
export function maxRelDiff(a, b) {
  if (typeof a === 'number') {
    const s = Math.max(Math.abs(a), Math.abs(b));
    return s === 0 || (Number.isNaN(a) && Number.isNaN(b)) ? 0 : Math.abs(a - b) / s;
  }
  if (a && typeof a === 'object') return Math.max(0, ...Object.keys(a).map((k) => maxRelDiff(a[k], b[k])));
  return 0;
}

/** Runs fn, which must throw a MagcalError with `code`; returns the error. */
export function throwsCode(fn, code, messageRe) {
  let err;
  try {
    fn();
  } catch (e) {
    err = e;
  }
  assert.ok(err, `expected ${code}, nothing was thrown`);
  assert.equal(err.name, 'MagcalError', `expected a MagcalError, got ${err}`);
  assert.equal(err.code, code, `expected ${code}, got ${err.code}: ${err.message}`);
  if (messageRe) assert.match(err.message, messageRe);
  return err;
}
