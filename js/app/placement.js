// Where an import's samples go, and how many of them fit. Sets known only
// by a name (text labels in the azimuth column, or the core's "turn N" from
// splitting an unlabelled log) have no heading, by the core's rule (as
// `magcal calibrate` reads the same file: compass names are names too);
// the page holds them on the session's list in the log's order and
// calibrates them as unknown headings (set-labels.js). Then the
// per-azimuth and total caps: what is kept, what is not, and, when asked,
// an even decimation instead of a cut.

/**
 * @param {string[]} names the sets' names in order of first appearance (the core's grouping)
 * @param {number[]} list the session's azimuths
 * @returns {{azimuths: number[], rule: string, error: string}}
 */
export function placeSets(names, list) {
  if (names.length > list.length)
    return { azimuths: [], rule: '', error: `${names.length} sets (${names.slice(0, 3).join(', ')}${names.length > 3 ? ', …' : ''}) but the azimuth list has ${list.length}: set a list of ${names.length} azimuths first (Capture, Azimuths)` };
  return { azimuths: names.map((_, k) => list[k]), rule: 'in the log\'s order on the azimuth list, headings unknown (as magcal calibrate)', error: '' };
}

/**
 * Per azimuth: how many samples the file brings and how many fit under the
 * session's caps (per azimuth and in total, after what it holds already).
 * The total budget is shared evenly, what an azimuth does not use going
 * to the others.
 * @param {Map<number, number>} incoming samples per azimuth, in order
 * @param {(az: number) => number} holding samples the session has there
 * @param {{maxSamplesPerAzimuth: number, maxTotalSamples: number}} caps
 * @param {number} total samples in the session now
 */
export function fitPlan(incoming, holding, caps, total) {
  const rows = [...incoming].map(([az, n]) => ({ az, n, room: Math.max(0, caps.maxSamplesPerAzimuth - holding(az)), keep: 0 }));
  let budget = Math.max(0, caps.maxTotalSamples - total);
  // Water-filling: the smallest demands are met first, the rest share what is left.
  const order = [...rows].sort((a, b) => Math.min(a.n, a.room) - Math.min(b.n, b.room));
  order.forEach((r, i) => {
    const share = Math.floor(budget / (order.length - i));
    r.keep = Math.min(r.n, r.room, share);
    budget -= r.keep;
  });
  const cut = rows.some((r) => r.keep < r.n);
  return { rows, cut, kept: rows.reduce((a, r) => a + r.keep, 0), dropped: rows.reduce((a, r) => a + r.n - r.keep, 0) };
}

/**
 * Indices of `keep` of `n` samples, evenly spread (the first always kept).
 * @param {number} n @param {number} keep
 */
export function evenIndices(n, keep) {
  const out = new Uint32Array(keep);
  for (let i = 0; i < keep; i++) out[i] = Math.floor((i * n) / keep);
  return out;
}
