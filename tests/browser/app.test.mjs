// The page as a test engineer uses it, one defect found per test:
// nothing lost (restore race, undo), nothing misread (imports with their
// own header, header-less files, the parser's messages, the cap), any
// screen and keyboard (390 px, shortcuts, names, axe-core) and figures. The
// page with 800,000 samples (no long main-thread task) is
// responsive.test.mjs.
// Each test failed on the page before its fix (run it there with
// MAGCAL_APP_ROOT pointing at a tree holding that page).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { launch, OUT, here, sessionInfo, samplesAt, importFile, frames } from './helpers.mjs';

// The package the Node side uses: this repository's js/ unless MAGCAL_JS
// names another copy (e.g. a committed snapshot while js/ is being edited).
const js = process.env.MAGCAL_JS ? pathToFileURL(`${process.env.MAGCAL_JS}/`).href : new URL('../../js/', import.meta.url).href;
const { createMagcal } = await import(new URL('src/index.node.js', js));
const { CaptureSession } = await import(new URL('src/capture/index.js', js));
const m = await createMagcal({ simulator: 'atStart' });
const sim = m.simulate({ seed: 16 });
const set = (k) => sim.sets[k];
/** A CSV of a set's samples with the given header and column order. */
const csv = (k, header, order = ['x', 'y']) =>
  `${header ? `${header}\n` : ''}${Array.from(set(k).x, (_, i) => order.map((c) => String(set(k)[c][i])).join(',')).join('\n')}\n`;

let env;
before(async () => {
  env = await launch();
});
after(async () => {
  await env?.close();
});

/** A stored session of the first `n` simulated azimuths, as the page would have saved it. */
function storedSession(n) {
  const s = new CaptureSession(m);
  for (let k = 0; k < n; k++) {
    s.setAzimuth(set(k).azimuthDeg);
    s.addSamples(set(k));
  }
  const out = { text: JSON.stringify(s), sum: s.checksum(), total: s.totalSamples };
  s.close();
  return out;
}

test('restore race: keys pressed before choosing do not replace the stored capture', async () => {
  const { page, context, errors } = await env.open();
  try {
    const stored = storedSession(3);
    await page.evaluate((t) => localStorage.setItem('magcal.session', t), stored.text);
    await page.reload();
    await page.waitForSelector('body[data-ready="true"]');
    await page.waitForSelector('#restore', { state: 'visible' });
    assert.match(await page.textContent('#restore-text'), new RegExp(`holds ${stored.total} samples at 3 of 8 azimuths \\(0°, 45°, 90°\\)\\.$`));
    // The person presses S (simulate), then N and 1, instead of choosing.
    for (const k of ['s', 'n', '1']) await page.keyboard.press(k);
    await page.waitForTimeout(900);
    assert.equal(await page.evaluate(() => localStorage.getItem('magcal.session')), stored.text, 'the stored capture is untouched while the offer is open');
    await page.screenshot({ path: `${OUT}10-restore-dialog.png` });
    await page.click('#restore-yes');
    await page.waitForFunction(() => !document.querySelector('#restore[open]'));
    const info = await sessionInfo(page);
    assert.deepEqual({ total: info.total, sum: info.sum }, { total: stored.total, sum: stored.sum }, 'Restore brings back every stored sample');
    // Capture works again once the user has chosen, and focus is not lost.
    assert.notEqual(await page.evaluate(() => document.activeElement?.tagName), 'BODY');
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('two imports with different headers are each read with their own header (x,y then y,x)', async () => {
  const { page, context, errors } = await env.open();
  try {
    const s1 = await importFile(page, 'first.csv', csv(0, 'x,y'), {
      before: () => page.screenshot({ path: `${OUT}11-import-preview.png` }),
    });
    assert.match(s1, /Imported 360 samples from first\.csv/);
    await page.keyboard.press('n');
    await page.waitForFunction(() => document.querySelector('#current').textContent === '45°');
    const s2 = await importFile(page, 'second.csv', csv(1, 'y,x', ['y', 'x']));
    assert.match(s2, /Imported 360 samples from second\.csv/);
    assert.deepEqual(await samplesAt(page, 0), { x: [...set(0).x], y: [...set(0).y] }, 'first file at 0°');
    assert.deepEqual(await samplesAt(page, 45), { x: [...set(1).x], y: [...set(1).y] }, 'second file at 45°, x and y not swapped');
    assert.doesNotMatch(s2, /unreadable|could not be read/, 'its header is not an unreadable line');
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('a header-less recording (seq,time,x,y) is not misread as azimuths: the columns are confirmed first', async () => {
  const { page, context, errors } = await env.open();
  try {
    const k = 2;
    const text = Array.from(set(k).x, (_, i) => `${i + 1},${(0.01 * i).toFixed(2)},${set(k).x[i]},${set(k).y[i]}`).join('\n') + '\n';
    const status = await importFile(page, 'recording.txt', text, {
      before: async () => {
        assert.match(await page.textContent('#import-warning'), /no header/);
        assert.deepEqual(await page.evaluate(() => ['map-x', 'map-y', 'map-azimuth', 'map-time'].map((id) => document.getElementById(id).value)), ['2', '3', '-1', '1']);
        await page.screenshot({ path: `${OUT}12-import-headerless.png` });
      },
    });
    assert.match(status, /Imported 360 samples from recording\.txt/);
    const info = await sessionInfo(page);
    assert.deepEqual(info.azimuths, [0, 45, 90, 135, 180, 225, 270, 315], 'no bogus azimuths');
    assert.deepEqual(await samplesAt(page, 0), { x: [...set(k).x], y: [...set(k).y] });
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('broken files show the parser\'s own message, not "Imported 0 samples" in green', async () => {
  const { page, context } = await env.open();
  try {
    // A misspelt column chosen in the form, then random bytes.
    const cases = [
      { name: 'misspelt.csv', bytes: Buffer.from(csv(0, 'magx,magy')), opts: { x: 'mgx' }, form: 'mgx' },
      { name: 'noise.bin', bytes: Buffer.from(Array.from({ length: 3000 }, (_, i) => (i * 7919 + 13) % 251)), opts: {}, form: '' },
    ];
    for (const c of cases) {
      const p = m.createStreamParser(c.opts);
      p.feed(c.bytes);
      p.finish();
      const want = p.rejected[0].message;
      await page.fill('#xcol', c.form);
      await importFile(page, c.name, c.bytes, { confirm: false }).catch(() => {});
      await page.waitForFunction((w) => document.body.innerText.includes(w), want, { timeout: 5000 }).catch(() => {});
      const shown = await page.evaluate(() => document.body.innerText);
      assert.ok(shown.includes(want), `${c.name}: the page shows the parser's message "${want}"`);
      assert.doesNotMatch(await page.textContent('#source-status'), /Imported 0 samples/);
      if (await page.isVisible('#import-dialog')) {
        assert.equal(await page.isDisabled('#import-confirm'), true, 'nothing to import: the confirm button is off');
        if (c.name === 'misspelt.csv') await page.screenshot({ path: `${OUT}13-import-broken.png` });
        await page.click('#import-cancel');
      }
    }
  } finally {
    await context.close();
  }
});

test('the sample cap is reported with what was left out (issue 33: per azimuth, cut on request only)', async () => {
  const { page, context } = await env.open({ query: '?cap=1000' });
  try {
    // 5 turns of 360 samples under one header: 1,800 rows, 1,801 lines.
    const rows = Array.from({ length: 5 }, () => csv(0, '')).join('');
    await page.setInputFiles('#import', { name: 'long.csv', mimeType: 'text/csv', buffer: Buffer.from(`x,y\n${rows}`) });
    await page.waitForSelector('#import-dialog[open]');
    await page.click('#import-confirm');
    await page.waitForSelector('#fit-dialog[open]');
    assert.deepEqual(await page.$$eval('#fit-table tbody tr', (trs) => trs.map((tr) => [...tr.cells].map((c) => c.textContent))), [['0°', '1800', '1000', '800', 'every 1.80th']]);
    await page.click('#fit-first');
    await page.waitForFunction(() => /long\.csv/.test(document.querySelector('#source-status').textContent) && !document.querySelector('#import-run:not([hidden])'));
    const status = await page.textContent('#source-status');
    assert.match(status, /^Imported 1000 samples from long\.csv at 0°\. 800 samples of 1800 did not fit under the session's caps \(1000 per azimuth, 1000 in all\) and were left out, the last ones at each azimuth: 0° kept 1000 of 1800\.$/);
    assert.equal((await sessionInfo(page)).total, 1000);
    assert.deepEqual(await page.$$eval('#import-kept tbody tr', (trs) => trs.map((tr) => [tr.dataset.az, tr.dataset.n, tr.dataset.kept])), [['0', '1800', '1000']]);
  } finally {
    await context.close();
  }
});

test('Redo and New session can be undone (button, R key)', async () => {
  const { page, context, errors } = await env.open();
  try {
    await page.evaluate(([x, y, t]) => window.magcalApp.session.addSamples({ x, y, t }), [[...set(0).x], [...set(0).y], [...set(0).t]]);
    await frames(page);
    const before = await sessionInfo(page);
    await page.getByRole('button', { name: 'Redo azimuth 0°' }).click({ timeout: 10_000 });
    await page.waitForFunction(() => window.magcalApp.session.totalSamples === 0);
    await page.click('#undo', { timeout: 10_000 });
    assert.deepEqual(await sessionInfo(page), before, 'Undo brings back every sample of the redone azimuth');
    // R on the keyboard, then Undo too.
    await page.keyboard.press('r');
    await page.waitForFunction(() => window.magcalApp.session.totalSamples === 0);
    await page.click('#undo');
    assert.deepEqual(await sessionInfo(page), before);
    // New session: undoable as well.
    await page.click('#new-session');
    await page.waitForFunction(() => window.magcalApp.session.totalSamples === 0);
    await page.click('#undo');
    assert.deepEqual(await sessionInfo(page), before, 'Undo brings the previous session back');
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('Redo during Simulate is not stuck: the redone azimuth plays again', async () => {
  const { page, context, errors } = await env.open();
  try {
    await page.keyboard.press('s');
    const count = () => page.evaluate(() => window.magcalApp.session.sets.get(0).count);
    // The simulated turn completes (360 samples at 100 Hz), then Redo.
    await page.waitForFunction(() => window.magcalApp.session.sets.get(0).count >= 360, null, { timeout: 10_000 });
    await page.locator('#coverage-body tr[data-az="0"] .redo').click();
    assert.ok((await count()) < 360, 'Redo discarded the turn');
    await page.waitForFunction(() => window.magcalApp.session.sets.get(0).count > 40, null, { timeout: 10_000 }).catch(() => {});
    assert.ok((await count()) > 40, 'the simulator plays the redone azimuth again');
    await page.keyboard.press('s');
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('a session exported as magcal.session JSON opens bit for bit', async () => {
  const { page, context } = await env.open();
  try {
    const stored = storedSession(4);
    const s = CaptureSession.fromJSON(m, stored.text);
    await page.evaluate((t) => {
      // The page's own path for a document: Open session… with a file.
      const dt = new DataTransfer();
      dt.items.add(new File([t], 'in.json', { type: 'application/json' }));
      const input = document.getElementById('open-session-file');
      input.files = dt.files;
      input.dispatchEvent(new Event('change'));
    }, stored.text).catch(() => {});
    await page.waitForFunction((n) => window.magcalApp.session.totalSamples === n, stored.total, { timeout: 10_000 });
    assert.equal((await sessionInfo(page)).sum, stored.sum, 'opened bit for bit');
    const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 10_000 }), page.click('#export-session', { timeout: 10_000 })]);
    const doc = JSON.parse(await readFile(await dl.path(), 'utf8'));
    assert.equal(doc.schema, 'magcal.session');
    const back = CaptureSession.fromJSON(m, doc);
    assert.equal(back.checksum(), s.checksum(), 'the export holds the same samples');
    back.close();
    s.close();
  } finally {
    await context.close();
  }
});

export { here };

/** Puts the 8 simulated azimuths into the page's session and calibrates with C. */
async function captureAll(page) {
  const sets = sim.sets.map((s) => ({ az: s.azimuthDeg, x: [...s.x], y: [...s.y], t: [...s.t] }));
  await page.evaluate((all) => {
    const s = window.magcalApp.session;
    for (const a of all) {
      s.setAzimuth(a.az);
      s.addSamples(a);
    }
    s.flushCoverage();
  }, sets);
  await page.keyboard.press('c');
  await page.waitForSelector('#cal-values', { timeout: 20_000 });
  await frames(page);
}

/** axe-core's violations on the page as it is now (axe.min.js from tests/browser/node_modules). */
async function axe(page) {
  if (!(await page.evaluate(() => 'axe' in window))) await page.addScriptTag({ path: here('./node_modules/axe-core/axe.min.js') });
  const r = await page.evaluate(() => window.axe.run(document, { resultTypes: ['violations'] }));
  return r.violations.map((v) => `${v.id} (${v.impact}): ${v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join(' | ')}`);
}

test('a 390 px phone (and 360 px, and a 1366 px screen at 200 % zoom): no horizontal scroll, every control on screen', async () => {
  // 200 % zoom of a 1366 px window is a 683 CSS px viewport at 2 device pixels per CSS pixel.
  for (const [width, scale] of [[390, 1], [360, 1], [683, 2]]) {
    const { page, context } = await env.open({ width, height: 844, scale });
    try {
      const overflow = () => page.evaluate(() => ({ scroll: document.documentElement.scrollWidth, inner: innerWidth }));
      let o = await overflow();
      assert.ok(o.scroll <= o.inner, `${width} px, empty page: scrollWidth ${o.scroll} > ${o.inner}`);
      await captureAll(page);
      o = await overflow();
      assert.ok(o.scroll <= o.inner, `${width} px, calibrated: scrollWidth ${o.scroll} > ${o.inner}`);
      for (const id of ['simulate', 'redo-current', 'calibrate', 'import-button']) {
        const box = await page.locator(`#${id}`).boundingBox();
        assert.ok(box.x >= 0 && box.x + box.width <= width, `#${id} is off screen at ${width} px`);
      }
      const redo = await page.locator('#coverage-body tr[data-az="315"] .redo').boundingBox();
      assert.ok(redo.x + redo.width <= width, `the last row's Redo is off screen at ${width} px`);
      if (width === 390) await page.screenshot({ path: `${OUT}20-phone-390.png`, fullPage: true });
    } finally {
      await context.close();
    }
  }
});

test('axe-core: zero violations (calibrated page, import preview, restore offer)', async () => {
  const { page, context } = await env.open();
  try {
    await captureAll(page);
    assert.deepEqual(await axe(page), [], 'calibrated page');
    await importFile(page, 'a.csv', csv(0, 'x,y'), { confirm: false });
    assert.deepEqual(await axe(page), [], 'import preview open');
    await page.click('#import-cancel');
    await page.reload();
    await page.waitForSelector('#restore', { state: 'visible' });
    assert.deepEqual(await axe(page), [], 'restore offer open');
  } finally {
    await context.close();
  }
});

test('keyboard: shortcuts can be turned off (and stay off), focus returns after an import, names say the azimuth', async () => {
  const { page, context, errors } = await env.open();
  try {
    // File choosers are intercepted from the start (turning that on takes a round trip).
    const choosers = [];
    page.on('filechooser', (c) => choosers.push(c));
    // Off: N does nothing; the choice survives a reload.
    await page.check('#shortcuts-enabled', { timeout: 10_000 }).catch(() => {});
    await page.uncheck('#shortcuts-enabled', { timeout: 10_000 });
    await page.locator('body').press('n');
    await frames(page);
    assert.equal(await page.textContent('#current'), '0°', 'shortcuts off: N does nothing');
    await page.reload();
    await page.waitForSelector('body[data-ready="true"]');
    assert.equal(await page.isChecked('#shortcuts-enabled'), false, 'the choice is kept');
    await page.check('#shortcuts-enabled');
    // A keyboard-only import: focus comes back to the import button, shortcuts work.
    await page.focus('#import-button');
    await page.keyboard.press('Enter');
    for (let i = 0; i < 100 && !choosers.length; i++) await page.waitForTimeout(100);
    assert.ok(choosers.length, 'Enter on the import button opens the file chooser');
    await choosers[0].setFiles({ name: 'kb.csv', mimeType: 'text/csv', buffer: Buffer.from(csv(0, 'x,y')) });
    await page.waitForSelector('#import-dialog[open]', { timeout: 10_000 });
    assert.equal(await page.evaluate(() => document.activeElement.id), 'import-confirm', 'the dialog takes the focus');
    await page.keyboard.press('Enter');
    await page.waitForFunction(() => document.querySelector('#source-status').textContent.includes('kb.csv'));
    assert.equal(await page.evaluate(() => document.activeElement.id), 'import-button', 'focus is back on the import button');
    await page.keyboard.press('n');
    await page.waitForFunction(() => document.querySelector('#current').textContent === '45°', null, { timeout: 10_000 });
    // Row buttons are named by their azimuth; statuses that stopped being true are gone.
    const names = await page.$$eval('#coverage-body .redo', (bs) => bs.map((b) => b.textContent.replace(/\s+/g, ' ').trim()));
    assert.deepEqual(names, [0, 45, 90, 135, 180, 225, 270, 315].map((a) => `Redo azimuth ${a}°`));
    assert.doesNotMatch(await page.textContent('#action-status'), /complete at 0°/, 'the turn message of 0° is cleared at 45°');
    await page.evaluate(() => window.magcalApp.session.addSample(1, 2));
    await frames(page);
    assert.match(await page.textContent('#coverage-body tr[data-az="45"] .numbers'), /· 0 turns · 1 sample$/, 'plural forms');
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('figures: HiDPI canvases, units on the axes, a palette and legend for 8 azimuths, Fig. 6 one ring when good, PNG export', async () => {
  const { page, context, errors } = await env.open({ scale: 2 });
  try {
    await captureAll(page);
    // Sharp on a 2x screen: the backing store is in device pixels.
    const sizes = await page.$$eval('canvas', (cs) => cs.map((c) => ({ id: c.id, w: c.width, css: c.clientWidth })));
    for (const c of sizes) assert.equal(c.w, 2 * Math.round(c.css), `${c.id}: ${c.w} device pixels for ${c.css} CSS pixels`);
    // Axes carry the unit; choosing gauss relabels them and the report.
    assert.match(await page.getAttribute('#plot-raw', 'aria-label'), /x from −?\d+ to \d+ counts/);
    await page.selectOption('#unit', 'G');
    await page.waitForFunction(() => / G$/.test(document.querySelector('#plot-raw').getAttribute('aria-label')));
    assert.match(await page.textContent('#report'), /b \(G\)/);
    await page.selectOption('#unit', 'counts');
    // 8 azimuths, 8 clearly different colours (RGB distance > 80 between any two).
    const cols = await page.$$eval('#legend .swatch', (ss) => ss.map((s) => getComputedStyle(s).backgroundColor.match(/\d+/g).map(Number)));
    assert.equal(cols.length, 8, 'a legend entry per azimuth');
    let closest = Infinity;
    for (let i = 0; i < cols.length; i++) for (let j = 0; j < i; j++) closest = Math.min(closest, Math.hypot(...cols[i].map((v, k) => v - cols[j][k])));
    assert.ok(closest > 80, `two azimuth colours are only ${closest.toFixed(0)} apart`);
    // Zoom: twice as close with the + button, back with a double click.
    const xRange = async () => (await page.getAttribute('#plot-raw', 'aria-label')).match(/x from (−?[\d.]+) to (−?[\d.]+)/).slice(1).map((v) => Number(v.replace('−', '-')));
    const [a0, a1] = await xRange();
    await page.getByRole('button', { name: 'Zoom into Fig. 3' }).click({ timeout: 10_000 });
    await frames(page);
    const [b0, b1] = await xRange();
    assert.ok(Math.abs((b1 - b0) / (a1 - a0) - 0.5) < 0.05, `zoomed x range ${b0}..${b1} from ${a0}..${a1}`);
    await page.dblclick('#plot-raw');
    await frames(page);
    assert.deepEqual(await xRange(), [a0, a1], 'a double click shows the whole figure again');
    // Focus one azimuth from the legend.
    await page.click('#legend button[data-az="90"]');
    await page.waitForSelector('#legend button[data-az="90"][aria-pressed="true"]');
    await page.locator('.plots').screenshot({ path: `${OUT}31-plots-focus-90.png` });
    await page.click('#legend button[data-az="90"]');
    await frames(page);
    // Fig. 6: a good calibration is one ring inside the ±1 % band...
    const good = Number(await page.getAttribute('#plot-calibrated', 'data-radius-max'));
    assert.ok(good < 0.01, `good calibration: largest radius error ${good}`);
    await page.locator('.plots').screenshot({ path: `${OUT}30-plots-after.png` });
    // ...and a bad one (K = I, b = c*: the ellipses left as they are) visibly is not.
    await page.evaluate(() => {
      const s = window.magcalApp.session;
      s.calibration = { ...s.calibration, K: [[1, 0], [0, 1]] };
      s.changed('test');
      s.calibrationRevision = s.revision;
    });
    await frames(page);
    const bad = Number(await page.getAttribute('#plot-calibrated', 'data-radius-max'));
    assert.ok(bad > 0.05, `bad calibration: largest radius error ${bad}`);
    await page.locator('#plot-calibrated').screenshot({ path: `${OUT}32-fig6-bad-calibration.png` });
    // PNG export of a figure, at device resolution, with the legend under it.
    const [dl] = await Promise.all([page.waitForEvent('download'), page.click('button.png[data-canvas="plot-calibrated"]')]);
    const png = await readFile(await dl.path());
    assert.deepEqual([...png.subarray(1, 4)], [0x50, 0x4e, 0x47], 'a PNG file');
    assert.equal(png.readUInt32BE(16), sizes.find((c) => c.id === 'plot-calibrated').w, 'at device resolution');
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});
