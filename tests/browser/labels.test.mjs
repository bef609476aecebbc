// Compass labels, one rule (issue 33): a file whose azimuth column holds
// compass names is grouped and calibrated in the page as the core does it
// for the CLI: one set per label in order of first appearance, headings
// unknown (no azimuth-offset model), the same K and b.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { launch, OUT, here, importFile, reloadAndRestore } from './helpers.mjs';

let env;
before(async () => {
  env = await launch();
});
after(async () => {
  await env?.close();
});

const FILE = here('../../examples/data/labelled-keyvalue.txt');
const NATIVE = process.env.MAGCAL_CLI ?? here('../../build/bin/magcal');
const COMPASS = ['north', 'northeast', 'east', 'southeast', 'south', 'southwest', 'west', 'northwest'];
/** `magcal calibrate FILE --json` of the Node CLI (the core in wasm) and, when built, the native one. */
const cliDocs = () => [['node', [here('../../js/bin/magcal.js')]], ...(existsSync(NATIVE) ? [[NATIVE, []]] : [])]
  .map(([cmd, pre]) => ({ cmd, doc: JSON.parse(execFileSync(cmd, [...pre, 'calibrate', FILE, '--json'], { encoding: 'utf8' })) }));

test('compass labels: the page\'s sets and calibration are the CLI\'s (labels, unknown headings, same K and b), also after a reload', { timeout: 120_000 }, async () => {
  const { page, context, errors } = await env.open();
  try {
    await importFile(page, 'labelled-keyvalue.txt', { path: FILE }, {
      before: async () => {
        assert.match(await page.textContent('#import-warning'), /headings unknown \(as magcal calibrate\): north \(slot 0°\), northeast \(slot 45°\)/);
        assert.doesNotMatch(await page.textContent('#import-warning'), /bearing/);
      },
    });
    await page.keyboard.press('c');
    await page.waitForSelector('#cal-values', { timeout: 30_000 });
    const got = await page.evaluate(() => { const c = window.magcalApp.session.calibration; return { K: c.K, b: c.b, off: c.azimuthOffset, sets: c.report.azimuths.map((a) => ({ label: a.label, az: a.azimuthDeg, samples: a.samples })) }; });
    const docs = cliDocs();
    for (const { cmd, doc } of docs) {
      assert.deepEqual(got.sets.map((s) => s.label), doc.report.azimuths.map((a) => a.label), `${cmd}: the same sets, in order`);
      assert.deepEqual(got.sets.map((s) => s.samples), doc.report.azimuths.map((a) => a.samples), `${cmd}: the same samples per set`);
      assert.equal(got.off, null, 'no azimuth-offset model: the headings are unknown');
      assert.equal(doc.azimuth_offset ?? null, null, `${cmd}: none in the CLI either`);
      for (let i = 0; i < 2; i++) {
        assert.ok(Math.abs(got.b[i] - doc.b[i]) <= 1e-9 * Math.abs(doc.b[i]), `${cmd}: b[${i}] ${got.b[i]} vs ${doc.b[i]}`);
        for (let j = 0; j < 2; j++) assert.ok(Math.abs(got.K[i][j] - doc.K[i][j]) <= 1e-9, `${cmd}: K[${i}][${j}] ${got.K[i][j]} vs ${doc.K[i][j]}`);
      }
    }
    assert.deepEqual(got.sets.map((s) => s.label), COMPASS);
    assert.ok(got.sets.every((s) => Number.isNaN(s.az)));
    console.log(`# page vs ${docs.map((d) => d.cmd).join(' and ')}: b = (${got.b.map((v) => v.toFixed(4)).join(', ')}), no offset model`);
    assert.deepEqual((await page.locator('#report table.azimuth-report tbody td:first-child').allTextContents()), COMPASS);
    await page.locator('#report').screenshot({ path: `${OUT}72-compass-labels.png` });
    // Restored: the same calibration again (the names are kept with the stored session).
    await reloadAndRestore(page);
    await page.keyboard.press('c');
    await page.waitForFunction(() => window.magcalApp.session.calibrationCurrent && window.magcalApp.session.calibration.report.azimuths[0].label === 'north', null, { timeout: 30_000 });
    const again = await page.evaluate(() => window.magcalApp.session.calibration.b);
    assert.deepEqual(again, got.b);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});
