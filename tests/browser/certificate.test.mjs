// The calibration certificate (issue 33): printed through Chromium to PDF,
// its content read in print media against the calibration, the core's
// limits, the live check's deviation card and the SHA-256 of the exported
// samples computed here.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { createHash } from 'node:crypto';
import { readFile, writeFile, rm } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join, basename } from 'node:path';
import { launch, OUT, here, importFile } from './helpers.mjs';
import { liveCheckedPage, axe } from './live-helpers.mjs';

let env;
before(async () => {
  env = await launch();
});
after(async () => {
  await env?.close();
});

test('the certificate prints to PDF alone, with unit, date, version, the inputs\' SHA-256, K, b ± stderr, the predicted error, grade, bands, PASS/FAIL and the deviation card', { timeout: 180_000 }, async () => {
  const { page, context, errors, m } = await liveCheckedPage(env);
  try {
    await page.evaluate(() => { window.print = () => { document.body.dataset.printed = String(Number(document.body.dataset.printed ?? 0) + 1); }; });
    // A unit id is required and checked.
    await page.fill('#cert-unit-id', 'bad<id>');
    await page.click('#print-certificate');
    assert.match(await page.textContent('#action-status'), /^Unit id: give 1 to 64 letters, digits, spaces or \. _ - \/, got 'bad<id>'\./);
    assert.equal(await page.evaluate(() => document.body.dataset.printed), undefined, 'no print without a unit id');
    await page.fill('#cert-unit-id', 'RIG-7 / 0042');
    await page.fill('#pass-deg', '2');
    await page.dispatchEvent('#pass-deg', 'change');
    await page.click('#print-certificate');
    await page.waitForFunction(() => document.body.dataset.printed === '1', null, { timeout: 30_000 });

    // The SHA-256 is that of the exported CSV below its comment line.
    const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-csv')]);
    const csv = await readFile(await download.path(), 'utf8');
    assert.match(csv, /^# magcal page export /);
    const sha = createHash('sha256').update(csv.slice(csv.indexOf('\n') + 1)).digest('hex');

    const cal = await page.evaluate(() => { const c = window.magcalApp.session.calibration; return { K: c.K, b: c.b, s: c.report.bStderr, err: c.report.predictedRollRmsDeg, grade: c.report.quality.grade }; });
    const card = await page.evaluate(() => window.magcalApp.live.card().overall);
    const pkg = JSON.parse(await readFile(here('../../js/package.json'), 'utf8'));
    const bands = m.limits().gradeBandDeg;

    // Print media: only the certificate is laid out, with the numbers.
    await page.emulateMedia({ media: 'print' });
    assert.equal(await page.evaluate(() => getComputedStyle(document.querySelector('main')).display), 'none', 'the page itself is not printed');
    assert.equal(await page.evaluate(() => getComputedStyle(document.querySelector('#certificate')).display), 'block');
    const text = await page.innerText('#certificate');
    const fmtU = (v) => (Math.abs(v) >= 1000 ? v.toFixed(1) : Number(v.toPrecision(4)).toString());
    assert.equal(await page.textContent('#cert-unit'), 'RIG-7 / 0042');
    assert.match(await page.textContent('#cert-date'), /^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ$/);
    assert.equal(await page.textContent('#cert-version'), `magcal ${pkg.version}`);
    assert.equal(await page.textContent('#cert-sha256'), sha);
    assert.equal(await page.innerText('#cert-K'), `${cal.K[0][0].toFixed(6)}\t${cal.K[0][1].toFixed(6)}\n${cal.K[1][0].toFixed(6)}\t${cal.K[1][1].toFixed(6)}`);
    assert.equal(await page.innerText('#cert-b'), `${fmtU(cal.b[0])} ± ${fmtU(cal.s[0])}\n${fmtU(cal.b[1])} ± ${fmtU(cal.s[1])}`);
    assert.ok(cal.s.every((v) => Number.isFinite(v) && v > 0), 'b has a standard error');
    assert.match(text, /b \(counts\)/);
    assert.equal(await page.textContent('#cert-predicted'), `${cal.err.toFixed(3)}°`);
    assert.equal(await page.textContent('#cert-grade'), cal.grade);
    assert.equal(await page.textContent('#cert-bands'), `A ≤ ${bands[0]}°, B ≤ ${bands[1]}°, C ≤ ${bands[2]}°, D ≤ ${bands[3]}°, E above (predicted roll error on new turns)`);
    const pass = cal.err <= 2;
    assert.equal(await page.textContent('#cert-verdict'), `${pass ? 'PASS' : 'FAIL'}: predicted roll error ${cal.err.toFixed(3)}° ${pass ? '≤' : '>'} the limit of 2°`);
    assert.equal(await page.getAttribute('#cert-card', 'data-present'), 'true');
    assert.equal(Number(await page.getAttribute('#cert-card', 'data-rms')), card.rmsDeg);
    assert.match(text, new RegExp(`RMS ${card.rmsDeg.toFixed(3)}°`));
    assert.equal(await page.locator('#cert-card tbody tr').count(), 12, 'the 12 bins of the card');

    const pdfPath = `${OUT}certificate.pdf`;
    const pdf = await page.pdf({ path: pdfPath, format: 'A4', printBackground: true });
    assert.equal(pdf.subarray(0, 5).toString('latin1'), '%PDF-');
    const pages = (pdf.toString('latin1').match(/\/Type\s*\/Page\b/g) ?? []).length;
    assert.ok(pages >= 1 && pages <= 2, `the certificate prints on 1-2 A4 pages, got ${pages}`);
    console.log(`# certificate: ${pdf.length} bytes of PDF, ${pages} page(s), SHA-256 ${sha.slice(0, 16)}…`);
    await page.screenshot({ path: `${OUT}certificate.png`, fullPage: true });
    await page.emulateMedia({ media: 'screen' });
    assert.deepEqual(await axe(page), [], 'axe-core with the certificate filled');
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('a stale calibration gets no certificate: the page says to calibrate again', { timeout: 120_000 }, async () => {
  const { page, context, errors } = await env.open();
  const path = join(tmpdir(), `magcal-cert-${process.pid}.csv`);
  try {
    await importFile(page, 'capture.csv', { path: here('../../examples/data/capture.csv') });
    await page.keyboard.press('c');
    await page.waitForSelector('#cal-values', { timeout: 30_000 });
    await writeFile(path, 'azimuth_deg,x,y\n0,100,1\n0,101,2\n');
    await importFile(page, basename(path), { path });
    await page.evaluate(() => { window.print = () => { document.body.dataset.printed = 'yes'; }; });
    await page.fill('#cert-unit-id', 'U1');
    await page.click('#print-certificate');
    assert.match(await page.textContent('#action-status'), /^The samples changed since this calibration: calibrate again \(C\) before printing its certificate\./);
    assert.equal(await page.evaluate(() => document.body.dataset.printed), undefined);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
    await rm(path, { force: true });
  }
});
