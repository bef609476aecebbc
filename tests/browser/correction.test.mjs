// The live check offers the roll correction (issue 27): the card against
// an encoder shows a deviation, the page fits the correction through the
// package (the core's fit), shows the card before and after, and the
// calibration carries it: the live roll, the JSON (schema version 2) and the
// saved session.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { launch, OUT, reloadAndRestore } from './helpers.mjs';
import { liveCheckedPage, axe } from './live-helpers.mjs';
import { calibrationFromJSON } from '../../js/src/index.node.js';

let env;
before(async () => {
  env = await launch();
});
after(async () => {
  await env?.close();
});

const rad = Math.PI / 180;
/** An encoder that reads 1.2 sin 2r + 0.7 cos r degrees off (r the true roll). */
const deviation = (r) => 1.2 * Math.sin(2 * r * rad) + 0.7 * Math.cos(r * rad);

test('a deviation on the live card: the core\'s correction fitted, the card before and after, and the calibration carries it (JSON v2, saved)', { timeout: 180_000 }, async () => {
  const { page, context, errors, m, live } = await liveCheckedPage(env, { deviation });
  try {
    await page.waitForSelector('#live-correct:not([hidden])');
    const cal = await page.evaluate(() => { const c = window.magcalApp.session.calibration; return { K: c.K, b: c.b, azimuthOffset: c.azimuthOffset, correction: c.correction ?? null }; });
    assert.equal(cal.correction, null);
    // The same fit in Node through the package (the core's, as magcal verify --fit-correction).
    const enc = Float64Array.from(live.trueRollDeg, (r) => r + 12.5 + deviation(r));
    const want = m.verify(cal, { x: live.x, y: live.y }, enc, { headingDeg: 90, bins: 12, fitCorrection: true });
    assert.ok(want.correction.fitted, want.correction.reason);
    await page.click('#live-correct');
    await page.waitForSelector('#live-correction-summary', { timeout: 30_000 });
    const got = await page.evaluate(() => Object.fromEntries(Object.entries(document.querySelector('#live-correction-summary').dataset).map(([k, v]) => [k, Number(v)])));
    assert.equal(got.order, want.correction.order);
    assert.ok(Math.abs(got.beforeRms - want.overall.rmsDeg) < 1e-12, `before ${got.beforeRms} vs ${want.overall.rmsDeg}`);
    assert.ok(Math.abs(got.afterRms - want.correction.overall.rmsDeg) < 1e-12, `after ${got.afterRms} vs ${want.correction.overall.rmsDeg}`);
    assert.ok(got.beforeRms > 0.5 && got.afterRms < got.beforeRms / 4, `the correction removes the deviation: RMS ${got.beforeRms} -> ${got.afterRms} deg`);
    console.log(`# correction of order ${got.order}: live RMS ${got.beforeRms.toFixed(3)} -> ${got.afterRms.toFixed(3)} deg`);
    assert.equal(await page.locator('#live-correction table').count(), 2, 'the card before and after');
    assert.match(await page.textContent('#live-status'), /^Correction of order \d applied: the calibration carries it .* the page says the correction stays here\)\.$/);
    assert.equal(await page.isHidden('#live-correct'), true, 'offered once per calibration');

    // The calibration carries it: the package's own mapping of the fit, the JSON v2, the card recomputed with it.
    const terms = [...want.correction.terms].sort((a, b) => a.k - b.k);
    const carried = await page.evaluate(() => window.magcalApp.session.calibration.correction);
    assert.deepEqual(carried, { order: want.correction.order, constantDeg: want.correction.constantDeg, sinDeg: terms.map((t) => t.sinDeg), cosDeg: terms.map((t) => t.cosDeg) });
    const json = JSON.parse(await page.textContent('#export-json'));
    assert.equal(json.version, 2);
    assert.equal(json.correction.order, want.correction.order);
    const back = calibrationFromJSON(JSON.stringify(json));
    assert.deepEqual(back.correction, carried, 'the JSON reads back to the same correction');
    const after = m.verify(back, { x: live.x, y: live.y }, enc, { headingDeg: 90, bins: 12 });
    await page.waitForFunction((r) => Math.abs(Number(document.querySelector('#live-card').dataset.rms) - r) < 1e-9, after.overall.rmsDeg, { timeout: 10_000 });
    assert.ok(after.overall.rmsDeg < got.beforeRms / 4, `the corrected calibration's card: RMS ${after.overall.rmsDeg}`);
    assert.equal(await page.evaluate(() => window.magcalApp.session.calibrationCurrent), true);
    await page.locator('#live-panel').screenshot({ path: `${OUT}45-live-correction.png` });
    assert.deepEqual(await axe(page), [], 'axe-core with the correction shown');

    // Saved with the session: after a reload and Restore the calibration still carries it.
    await page.click('#live-stop');
    await reloadAndRestore(page);
    assert.deepEqual(await page.evaluate(() => window.magcalApp.session.calibration?.correction), carried);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});
