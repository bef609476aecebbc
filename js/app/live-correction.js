// The roll correction offered by the live check (issue 27): where the
// deviation card against the reference shows a deviation, the core fits the
// correction (magcal.verify with fitCorrection, the fit behind `magcal
// verify --fit-correction`), the page shows the card before and after it,
// and the calibration then carries it: apply() and the live check use it,
// the saved session and the JSON (schema version 2) hold it.

/** @typedef {import('../index.d.ts').Magcal} Magcal */
/** @typedef {import('../index.d.ts').Calibration} Calibration */
/** @typedef {import('../index.d.ts').Verification} Verification */
/** @typedef {import('../index.d.ts').VerificationCorrection} VerificationCorrection */
/** @typedef {Verification['card']} DeviationCard */

/** @param {number} v @param {number} d */
const fmt = (v, d) => (Number.isFinite(v) ? v.toFixed(d) : '—');

/**
 * The calibration with the fitted correction as its RollCorrection (what
 * the core's corrected_calibration() stores: the constant, then the sine
 * and cosine of each harmonic in order), checked by the core's validate()
 * (a correction too steep to keep the roll one-to-one is refused there).
 * @param {Magcal} magcal @param {Calibration} cal @param {VerificationCorrection} fitted
 * @returns {Calibration}
 */
export function correctedCalibration(magcal, cal, fitted) {
  const terms = [...fitted.terms].sort((a, b) => a.k - b.k);
  const correction = { order: fitted.order, constantDeg: fitted.constantDeg, sinDeg: terms.map((t) => t.sinDeg), cosDeg: terms.map((t) => t.cosDeg) };
  const next = { ...cal, correction };
  magcal.validateCalibration(next);
  return next;
}

/** One deviation card as a table (degrees). @param {string} caption @param {DeviationCard} card */
function cardTable(caption, card) {
  const rows = card.map((c) => `<tr><td>${fmt(c.fromDeg, 0)}–${fmt(c.toDeg, 0)}</td><td>${c.count}</td><td>${c.count ? fmt(c.meanDeg, 3) : '—'}</td><td>${c.count ? fmt(c.rmsDeg, 3) : '—'}</td></tr>`).join('');
  return `<table class="azimuth-report"><caption>${caption}</caption><thead><tr><th scope="col">Roll (°)</th><th scope="col">Samples</th><th scope="col">Mean (°)</th><th scope="col">RMS (°)</th></tr></thead><tbody>${rows}</tbody></table>`;
}

/**
 * The cards before and after the fitted correction, side by side, with the overall figures.
 * @param {Verification} v one with a fitted correction (fitAndApply's)
 */
export function beforeAfterHtml(v) {
  const c = /** @type {VerificationCorrection & { overall: import('../index.d.ts').VerificationStats }} */ (v.correction);
  return `<p id="live-correction-summary" data-before-rms="${v.overall.rmsDeg}" data-after-rms="${c.overall.rmsDeg}" data-order="${c.order}">Correction of order ${c.order} (the harmonic with the smallest held-out RMS) fitted by the core on ${v.samples} samples: RMS ${fmt(v.overall.rmsDeg, 3)}° before, ${fmt(c.overall.rmsDeg, 3)}° after; max ${fmt(v.overall.maxDeg, 3)}° before, ${fmt(c.overall.maxDeg, 3)}° after.</p>
    <div class="table-scroll before-after" tabindex="0" role="region" aria-label="Deviation card before and after the correction">
      ${cardTable('Before the correction', v.card)}${cardTable('After the correction', c.card)}</div>`;
}

/**
 * Fits the correction on the live samples kept with a reference and makes it
 * the session's calibration. `samples` {x, y}, `reference` in degrees.
 * Resolves to {verification, calibration}; throws with the core's reason
 * when none can be fitted.
 * @param {Magcal} magcal @param {import('./session-internals').AppSession} session with a calibration
 * @param {{ x: import('../index.d.ts').Numbers, y: import('../index.d.ts').Numbers }} samples
 * @param {import('../index.d.ts').Numbers} reference @param {number | null | undefined} headingDeg
 * @returns {Promise<{ verification: Verification, calibration: Calibration }>}
 */
export async function fitAndApply(magcal, session, samples, reference, headingDeg) {
  if (!magcal.simulatorLoaded) await magcal.loadSimulator();
  const cal = /** @type {Calibration} */ (session.calibration);
  const v = magcal.verify(cal, samples, reference, { headingDeg: headingDeg ?? undefined, bins: 12, fitCorrection: true });
  if (!v.correction?.fitted) throw new Error(`no correction fitted: ${v.correction?.reason ?? 'the core gave none'}`);
  const next = correctedCalibration(magcal, cal, v.correction);
  // A change (saved, redrawn) of the calibration alone: it is as current as the one it corrects.
  const current = session.calibrationCurrent;
  session.calibration = next;
  session.changed('corrected');
  if (current) session.calibrationRevision = session.revision;
  session.emit('calibrated', { calibration: next });
  return { verification: v, calibration: next };
}
