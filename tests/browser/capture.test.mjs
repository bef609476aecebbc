// The example page in Debian's headless Chromium, driven as a person would:
// connect a (mock) serial port, roll through 8 azimuths while a simulated
// device prints "t,x,y" lines in irregular chunks with garbage, survive an
// unplugged adapter and a page reload, calibrate, export. K and b must
// match calibrate() run in Node on the same samples.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdir, readFile, stat } from 'node:fs/promises';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { pathToFileURL } from 'node:url';
import { startServer } from '../../examples/browser/serve.mjs';
import { CHROMIUM_FLAGS } from '../../js/test/helpers/static-server.js';

const here = (p) => fileURLToPath(new URL(p, import.meta.url));
// The package the Node side uses: this repository's js/ unless MAGCAL_JS names another copy.
const js = process.env.MAGCAL_JS ? pathToFileURL(`${process.env.MAGCAL_JS}/`).href : new URL('../../js/', import.meta.url).href;
const { createMagcal, calibrationFromJSON } = await import(new URL('src/index.node.js', js));
const { CaptureSession } = await import(new URL('src/capture/index.js', js));
// MAGCAL_APP_ROOT: serve another tree (the previous page, for before/after screenshots); MAGCAL_OUT: where screenshots go.
const OUT = process.env.MAGCAL_OUT ?? here('./out/');

const m = await createMagcal({ simulator: 'atStart' });
const sim = m.simulate({ seed: 21 });
const enc = new TextEncoder();
const lineOf = (k, i) => `${10 * k + sim.sets[k].t[i]},${sim.sets[k].x[i]},${sim.sets[k].y[i]}`;
// \u0007 becomes a raw 0xFF byte (invalid UTF-8) in chunks().
const GARBAGE = ['ERR sensor timeout', '\u0000\u0007\u0007\u0041 binary', 'x,y,z', '# status ok', '12.5,abc,7'];

/** Lines [from, to) of azimuth k, with garbage lines among them. */
function text(k, from, to) {
  let s = '';
  for (let i = from; i < to; i++) {
    s += `${lineOf(k, i)}\n`;
    if (i % 37 === 5) s += `${GARBAGE[(i + k) % GARBAGE.length]}\n`;
  }
  return s;
}

/** Irregular chunks (1..97 bytes) as plain arrays for page.evaluate; binary garbage as raw bytes. */
function chunks(str, seed = 7) {
  const bytes = enc.encode(str).map((b) => (b === 7 ? 0xff : b));
  const out = [];
  let s = seed;
  for (let i = 0; i < bytes.length;) {
    s = (s * 1103515245 + 12345) % 2147483648;
    const n = 1 + (s % 97);
    out.push(Array.from(bytes.subarray(i, i + n)));
    i += n;
  }
  return out;
}

// Azimuth 3 (135°): port 1 fails after line 150 plus a cut-off line; port 2
// starts inside line 160: lines 150..160 are lost, as with a real cable.
const CUT = 150, RESUME = 160;
const expected = sim.sets.map((set, k) => {
  const keep = (i) => k !== 3 || i < CUT || i > RESUME;
  const idx = Array.from({ length: set.x.length }, (_, i) => i).filter(keep);
  // What the device printed, read back (String(-0) is "0").
  const [t, x, y] = [0, 1, 2].map((c) => Float64Array.from(idx, (i) => Number(lineOf(k, i).split(',')[c])));
  return { azimuthDeg: set.azimuthDeg, x, y, t };
});
const count = (k) => expected[k].x.length;

/** The checksum the page must show for azimuths 0..k-1 captured. */
function checksumUpTo(kEnd, current) {
  const s = new CaptureSession(m);
  for (let k = 0; k < kEnd; k++) {
    s.setAzimuth(expected[k].azimuthDeg);
    s.addSamples(expected[k]);
  }
  s.setAzimuth(current);
  const sum = s.checksum();
  s.close();
  return sum;
}

test('browser: capture 8 azimuths over (mock) Web Serial, disconnect, reload, calibrate, export', { timeout: 180_000 }, async () => {
  await mkdir(OUT, { recursive: true });
  const server = await startServer({ root: process.env.MAGCAL_APP_ROOT ?? here('../..'), port: 0 });
  const browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', args: CHROMIUM_FLAGS });
  const errors = [];
  try {
    const context = await browser.newContext({ viewport: { width: 1366, height: 900 }, acceptDownloads: true });
    await context.addInitScript({ path: here('./mock-serial.js') });
    const page = await context.newPage();
    page.on('console', (msg) => msg.type() === 'error' && errors.push(`console: ${msg.text()}`));
    page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
    page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()}`));
    await page.goto(`${server.url}/examples/browser/`);
    await page.waitForSelector('body[data-ready="true"]');
    assert.equal(await page.isVisible('#restore'), false, 'a fresh profile has nothing to restore');
    // The device protocol's module (70 KB gzip) is not loaded at page start: the first calibration (its id and C header) loads it.
    const deviceLoaded = () => page.evaluate(() => performance.getEntriesByType('resource').some((e) => /magcal_device\.mjs|\/src\/device\//.test(e.name)));
    assert.equal(await deviceLoaded(), false, 'no device module at page start');

    const row = (az) => page.locator(`#coverage-body tr[data-az="${az}"]`);
    const waitRow = (az, samples) => page.waitForFunction(([a, n]) => {
      const tr = document.querySelector(`#coverage-body tr[data-az="${a}"]`);
      return tr && Number(tr.dataset.samples) === n && Number(tr.dataset.turns) >= 1;
    }, [az, samples], { timeout: 20_000 });
    const push = (str, seed) => page.evaluate((c) => window.__serialMock.push(c, 1), chunks(str, seed));
    // The page renders on the next animation frame: wait for it, do not sample.
    const atAzimuth = (az) => page.waitForFunction((t) => document.querySelector('#current').textContent === t, `${az}°`, { timeout: 5000 });
    const next = async (k) => (k % 2 ? page.click('#next') : page.keyboard.press('n'));

    // Port 1: connect with a click; the device prints its header first.
    await page.selectOption('#baud', '230400');
    await page.click('#connect');
    await page.waitForFunction(() => window.__serialMock.current?.readable);
    assert.deepEqual(await page.evaluate(() => window.__serialMock.current.openOptions), { baudRate: 230400 });
    await push('t,x,y\n', 1);
    for (let k = 0; k < 3; k++) {
      await atAzimuth(sim.sets[k].azimuthDeg);
      await push(text(k, 0, 360), k + 2);
      await waitRow(sim.sets[k].azimuthDeg, count(k));
      const label = await row(sim.sets[k].azimuthDeg).locator('.numbers').textContent();
      assert.match(label, /^35\d° covered · gap \d+° · 1 turn · 360 samples$/, label);
      if (k === 1) await page.screenshot({ path: `${OUT}01-capturing.png`, fullPage: true });
      await next(k);
    }
    const rejects = await page.textContent('#reject-status');
    assert.match(rejects, /unreadable lines? skipped/, rejects);

    // Azimuth 135°: the adapter is unplugged inside a line.
    await atAzimuth(135);
    const line = lineOf(3, CUT);
    await push(text(3, 0, CUT) + line.slice(0, 12), 9);
    await page.evaluate(() => window.__serialMock.disconnect());
    await page.waitForSelector('#source-status[data-state="disconnected"]');
    assert.match(await page.textContent('#source-status'), /serial port was lost.*All \d+ samples are kept: connect again/);
    assert.equal(await row(135).getAttribute('data-samples'), String(CUT), 'samples before the cut are kept, the cut line is not');
    // Reconnect with the keyboard; the new port starts mid-line.
    await page.keyboard.press('k');
    await page.waitForFunction(() => window.__serialMock.ports.length === 2 && window.__serialMock.current?.readable);
    await push(lineOf(3, RESUME).slice(9) + '\n' + text(3, RESUME + 1, 360), 10);
    await waitRow(135, count(3));
    await next(3);
    for (let k = 4; k < 6; k++) {
      await push(text(k, 0, 360), k + 2);
      await waitRow(sim.sets[k].azimuthDeg, count(k));
      await next(k);
    }
    await atAzimuth(270);
    assert.match(await page.textContent('#missing'), /Still needed: a full turn at 270°, 315°/);

    // Reload in the middle of the capture: every sample must come back.
    const total = [0, 1, 2, 3, 4, 5].reduce((a, k) => a + count(k), 0);
    await page.waitForFunction((n) => document.querySelector('#save-status').dataset.samples === String(n), total);
    const before = await page.evaluate(() => ({ sum: window.magcalApp.session.checksum(), n: window.magcalApp.session.totalSamples }));
    for (let k = 0; k < 6; k++) {
      const got = await page.evaluate((a) => { const s = window.magcalApp.session.samples(a); return { x: [...s.x], y: [...s.y], t: [...s.t] }; }, expected[k].azimuthDeg);
      for (const c of ['x', 'y', 't']) assert.deepEqual(got[c], [...expected[k][c]], `azimuth ${expected[k].azimuthDeg}° column ${c}`);
    }
    assert.deepEqual(before, { sum: checksumUpTo(6, 270), n: total }, 'the page holds exactly the expected samples');
    await page.reload();
    await page.waitForSelector('body[data-ready="true"]');
    await page.waitForSelector('#restore', { state: 'visible' });
    assert.match(await page.textContent('#restore-text'), new RegExp(`holds ${total} samples at 6 of 8 azimuths \\(0°, 45°, 90°, 135°, 180°, 225°\\)\\.$`));
    await page.screenshot({ path: `${OUT}02-restore-offer.png` });
    await page.click('#restore-yes');
    // The restore runs in steps (an azimuth per task): done when the body says so.
    await page.waitForFunction(() => document.body.dataset.restore === 'restored');
    const after = await page.evaluate(() => ({ sum: window.magcalApp.session.checksum(), n: window.magcalApp.session.totalSamples }));
    assert.deepEqual(after, before, 'restored bit for bit (count and checksum)');
    await atAzimuth(270);
    for (let k = 0; k < 6; k++) assert.equal(await row(sim.sets[k].azimuthDeg).getAttribute('data-samples'), String(count(k)));

    // Port 3 after the reload: the header is not repeated; the session remembers it.
    await page.click('#connect');
    await page.waitForFunction(() => window.__serialMock.current?.readable);
    await push(lineOf(5, 359).slice(20) + '\n', 3);
    for (let k = 6; k < 8; k++) {
      await push(text(k, 0, 360), k + 2);
      await waitRow(sim.sets[k].azimuthDeg, count(k));
      if (k === 6) await next(k);
    }
    assert.match(await page.textContent('#missing'), /Every azimuth has a complete turn/);

    // Calibrate with the key; compare with Node on the same samples.
    assert.equal(await deviceLoaded(), false, 'no device module while capturing');
    await page.keyboard.press('c');
    await page.waitForSelector('#cal-values');
    const K = JSON.parse(await page.getAttribute('#cal-values', 'data-k'));
    const b = JSON.parse(await page.getAttribute('#cal-values', 'data-b'));
    const want = m.calibrate(expected.map(({ azimuthDeg, x, y }) => ({ azimuthDeg, x, y })));
    const rel = (a, w) => Math.abs(a - w) / Math.max(Math.abs(w), 1e-300);
    for (let i = 0; i < 2; i++) {
      assert.ok(rel(b[i], want.b[i]) <= 1e-9, `b[${i}] ${b[i]} vs ${want.b[i]}`);
      for (let j = 0; j < 2; j++) assert.ok(rel(K[i][j], want.K[i][j]) <= 1e-9, `K[${i}][${j}] ${K[i][j]} vs ${want.K[i][j]}`);
    }
    assert.match(await page.textContent('#quality-grade'), /^[A-E]$/);
    assert.equal(await page.locator('table.azimuth-report tbody tr').count(), 8);

    // Export: the downloaded JSON is a calibration document with the same K and b; the C header too.
    const [dl] = await Promise.all([page.waitForEvent('download'), page.keyboard.press('e')]);
    const doc = await readFile(await dl.path(), 'utf8');
    const cal = calibrationFromJSON(doc);
    assert.equal(JSON.parse(doc).schema, 'magcal.calibration');
    assert.deepEqual(cal.K, K);
    assert.deepEqual(cal.b, b);
    assert.equal(cal.report.azimuths.length, 8);
    await page.waitForFunction(() => document.querySelector('#export-header').textContent.length > 0, null, { timeout: 10_000 });
    assert.equal(await deviceLoaded(), true, 'the calibration loaded the device module for its C header');
    const header = await page.textContent('#export-header');
    assert.match(header, /static const double MAGCAL_K\[2\]\[2\] = \{\{[-\d.e]+, [-\d.e]+\}, \{[-\d.e]+, [-\d.e]+\}\};/);
    assert.ok(header.includes(`static const double MAGCAL_B[2] = {${b.map((v) => (/[.e]/.test(String(v)) ? String(v) : `${v}.0`)).join(', ')}};`));

    // The four plots: drawn (non-background pixels) and saved as screenshots.
    const inked = await page.evaluate(() => Object.fromEntries([...document.querySelectorAll('canvas')].map((c) => {
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      // Below the title band; the light border does not count either.
      for (let i = 4 * c.width * 24; i < d.length; i += 4) if (d[i] < 200 || d[i + 1] < 200 || d[i + 2] < 200) n++;
      return [c.id, n];
    })));
    // A blank plot with its placeholder note has about 600 such pixels.
    // Fig. 6 of a good calibration is one thin ring: fewer pixels than a cloud.
    for (const [id, n] of Object.entries(inked)) assert.ok(n > (id === 'plot-centres' ? 1500 : id === 'plot-calibrated' ? 3000 : 5000), `${id}: only ${n} drawn pixels`);
    for (const id of ['plot-raw', 'plot-centres', 'plot-translated', 'plot-calibrated']) {
      const path = `${OUT}${id}.png`;
      await page.locator(`#${id}`).screenshot({ path });
      assert.ok((await stat(path)).size > 5000, `${path} looks blank`);
    }
    await page.locator('.plots').screenshot({ path: `${OUT}03-plots.png` });
    await page.screenshot({ path: `${OUT}04-calibrated-page.png`, fullPage: true });
    console.log(`# screenshots in ${OUT}; drawn pixels per canvas: ${JSON.stringify(inked)}`);
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
    await server.close();
  }
});

// scripts/test-browser.sh runs this file: the page tests of app.test.mjs run with it.
await import('./app.test.mjs');
await import('./responsive.test.mjs');
