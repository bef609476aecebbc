// Comparison of two calibration JSON documents for the parity tests.
//
// Relative error is taken against max(|a|, |b|, scale of the field's unit):
// quantities that are small differences of large ones (a translation d_i of
// 0.01 counts out of centres of 1500, the stderr of a K that is exact) carry
// the absolute rounding error of their inputs, so plain relative error would
// measure cancellation, not disagreement.
const UNIT_FIELDS = {
  counts: ['b', 'optimal_centre', 'centre_spread_raw', 'centre_spread_translated', 'b_stderr', 'output_radius',
    'raw_centre', 'translation', 'semi_axes', 'radius', 'rms_geometric', 'turn_centre_spread', 'centre_stderr', 'm', 'n'],
  dimensionless: ['K', 'K_stderr', 'rms_algebraic'],
  degrees: ['angle_deg', 'coverage_deg', 'largest_gap_deg', 'gap_start_deg', 'predicted_roll_rms_deg', 'azimuth_deg'],
};

/** @returns {(key: string) => number} the scale of a field's unit in document `doc` */
export function scales(doc) {
  const counts = Math.max(Math.abs(doc.report?.output_radius ?? 0), ...doc.b.map(Math.abs), 1);
  const k = Math.max(...doc.K.flat().map(Math.abs));
  const table = new Map();
  for (const f of UNIT_FIELDS.counts) table.set(f, counts);
  for (const f of UNIT_FIELDS.dimensionless) table.set(f, f === 'rms_algebraic' ? 1 : k);
  for (const f of UNIT_FIELDS.degrees) table.set(f, 1);
  // Every angle in degrees (frame rotations, error budgets, ...) has the
  // scale of one degree, whether or not it is listed above.
  return (key) => table.get(key) ?? (key.endsWith('_deg') ? 1 : 0);
}

/**
 * Every difference between two documents: numbers as scaled relative error,
 * anything else as a mismatch.
 * @returns {{worst: number, where: string, mismatches: string[]}}
 */
export function compareDocs(a, b) {
  const scale = scales(b);
  let worst = 0, where = '';
  const mismatches = [];
  (function walk(x, y, path, field) {
    if (typeof x === 'number' && typeof y === 'number') {
      if (Number.isNaN(x) && Number.isNaN(y)) return;
      const s = Math.max(Math.abs(x), Math.abs(y), scale(field));
      const r = s === 0 ? 0 : Math.abs(x - y) / s;
      if (field !== "joint_iterations" && !(r <= worst)) ((worst = r), (where = `${path}: ${x} vs ${y}`));
      return;
    }
    if (x && y && typeof x === 'object' && typeof y === 'object') {
      const kx = Object.keys(x).sort().join(), ky = Object.keys(y).sort().join();
      if (kx !== ky) return void mismatches.push(`${path}: keys ${kx} vs ${ky}`);
      for (const k of Object.keys(x)) walk(x[k], y[k], `${path}.${k}`, Array.isArray(x) ? field : k);
      return;
    }
    if (x !== y) mismatches.push(`${path}: ${JSON.stringify(x)} vs ${JSON.stringify(y)}`);
  })(a, b, '', '');
  return { worst, where, mismatches };
}
