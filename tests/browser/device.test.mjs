// From the browser back to the device, on the app as a user gets
// it: the package is packed (npm pack js/), installed into an empty folder
// and served by its own `npx magcal app`; Chromium captures 8 azimuths over
// the mock serial port, calibrates, runs the live check on a new turn with
// an encoder column (the live roll against the simulated truth), sends the
// calibration to the simulated device in the mock (a corrupted packet is
// refused and reported, the next one acknowledged and read back; the bytes
// equal the package encoder's and the C receiver's answers), then reloads
// offline. The static build (`magcal app --build`) is served by Python's
// http.server and works offline too.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawn, spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, writeFileSync } from 'node:fs';
import { stat } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';
import { OUT, here } from './helpers.mjs';
import { cReceiver } from '../../js/test/helpers/firmware.js';
import { CHROMIUM_FLAGS } from '../../js/test/helpers/static-server.js';

const repo = fileURLToPath(new URL('../../', import.meta.url));
const npm = (args, cwd) => execFileSync('npm', args, { cwd, encoding: 'utf8', env: { ...process.env, npm_config_update_notifier: 'false' } });

let work, installed, m, enc, server, browser;

/** Starts a command that prints the URL it serves; resolves to {url, stop()}. */
function serve(cmd, args, cwd, pattern) {
  return new Promise((resolve, reject) => {
    const p = spawn(cmd, args, { cwd, stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '';
    const timer = setTimeout(() => { p.kill('SIGKILL'); reject(new Error(`${cmd} did not start: ${out}`)); }, 20_000);
    const look = (d) => {
      out += d;
      const hit = out.match(pattern);
      if (hit) {
        clearTimeout(timer);
        resolve({ url: hit[1], out: () => out, stop: () => new Promise((r) => { if (p.exitCode !== null || p.signalCode !== null) return r(undefined); p.once('exit', r); p.kill('SIGTERM'); }) });
      }
    };
    p.stdout.on('data', look);
    p.stderr.on('data', look);
    p.on('exit', (code) => { clearTimeout(timer); reject(new Error(`${cmd} exited (${code}): ${out}`)); });
  });
}

before(async () => {
  work = mkdtempSync(join(tmpdir(), 'magcal-app-'));
  // --ignore-scripts: the prepack guard is js/test/pack.test.mjs's subject; the files this app needs are checked here.
  const packed = JSON.parse(npm(['pack', '--json', '--ignore-scripts', '--pack-destination', work], join(repo, 'js')));
  const files = packed[0].files.map((f) => f.path);
  for (const f of ['app/index.html', 'app/app.js', 'app/sw.js', 'app/live-check.js', 'app/device-send.js', 'src/device/protocol.js', 'src/cli/app.js', 'dist/magcal_wasm.wasm'])
    assert.ok(files.includes(f), `${f} is in the package`);
  const app = join(work, 'app');
  execFileSync('mkdir', ['-p', app]);
  writeFileSync(join(app, 'package.json'), '{"name": "app", "private": true, "type": "module"}\n');
  npm(['install', '--no-audit', '--no-fund', '--offline', join(work, packed[0].filename)], app);
  installed = join(app, 'node_modules', 'magcal');
  // Node uses the installed copy too: the encoder whose bytes the page must send.
  ({ createMagcal: m } = await import(pathToFileURL(join(installed, 'src/index.node.js')).href));
  m = await m({ simulator: 'atStart' });
  enc = await import(pathToFileURL(join(installed, 'src/device/index.js')).href);
  // The installed command itself (what `npx magcal app` runs), so that stopping it stops the server.
  server = await serve(join(app, 'node_modules', '.bin', 'magcal'), ['app', '--port', '0'], app, /serving (http:\/\/127\.0\.0\.1:\d+\/app\/)/);
  browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', args: CHROMIUM_FLAGS });
});
after(async () => {
  await browser?.close();
  await server?.stop();
});

const encoder = new TextEncoder();
/** Byte chunks of `text` (irregular sizes) for the mock. */
function chunks(text, seed = 5) {
  const b = encoder.encode(text);
  const out = [];
  let s = seed;
  for (let i = 0; i < b.length;) {
    s = (s * 1103515245 + 12345) % 2147483648;
    const n = 1 + (s % 120);
    out.push(Array.from(b.subarray(i, i + n)));
    i += n;
  }
  return out;
}
const wrap = (d) => d - 360 * Math.round(d / 360);
/** Circular mean of angle differences, degrees. */
const circMean = (ds) => Math.atan2(ds.reduce((a, d) => a + Math.sin((d * Math.PI) / 180), 0), ds.reduce((a, d) => a + Math.cos((d * Math.PI) / 180), 0)) * (180 / Math.PI);

test('installed app: capture, calibrate, live check against the truth, send to the device, reload offline', { timeout: 240_000 }, async () => {
  const context = await browser.newContext({ viewport: { width: 1366, height: 900 } });
  await context.addInitScript({ path: here('./mock-serial.js') });
  const page = await context.newPage();
  const errors = [];
  page.on('console', (msg) => msg.type() === 'error' && errors.push(`console: ${msg.text()}`));
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  try {
    const res = await page.goto(server.url);
    assert.equal(res.headers()['content-type'], 'text/html; charset=utf-8');
    await page.waitForSelector('body[data-ready="true"]');
    // MIME types the page needs, from the installed package's server.
    for (const [p, type] of [['../dist/magcal_wasm.wasm', 'application/wasm'], ['app.js', 'text/javascript; charset=utf-8'], ['style.css', 'text/css; charset=utf-8']]) {
      const r = await fetch(new URL(p, server.url));
      assert.equal(r.headers.get('content-type'), type, p);
    }
    await page.waitForFunction(() => document.body.dataset.offline === 'ready', null, { timeout: 30_000 });

    // Capture 8 azimuths over the mock port, then calibrate.
    const sim = m.simulate({ seed: 33 });
    const push = (text, seed) => page.evaluate((c) => window.__serialMock.push(c, 1), chunks(text, seed));
    await page.click('#connect');
    await page.waitForFunction(() => window.__serialMock.current?.readable);
    await push('t,x,y\n', 1);
    for (let k = 0; k < sim.sets.length; k++) {
      const s = sim.sets[k];
      await page.waitForFunction((t) => document.querySelector('#current').textContent === t, `${s.azimuthDeg}°`);
      let text = '';
      for (let i = 0; i < s.x.length; i++) text += `${10 * k + s.t[i]},${s.x[i]},${s.y[i]}\n`;
      await push(text, k + 2);
      await page.waitForFunction(([a, n]) => Number(document.querySelector(`#coverage-body tr[data-az="${a}"]`)?.dataset.samples) === n, [s.azimuthDeg, s.x.length], { timeout: 30_000 })
        .catch(async (e) => {
          const info = await page.evaluate((a) => ({ row: document.querySelector(`#coverage-body tr[data-az="${a}"]`)?.dataset.samples, status: document.querySelector('#source-status').textContent, rejects: document.querySelector('#reject-status').textContent }), s.azimuthDeg);
          throw new Error(`azimuth ${s.azimuthDeg}: ${JSON.stringify(info)}: ${e.message}`);
        });
      if (k < sim.sets.length - 1) await page.click('#next');
    }
    await page.keyboard.press('c');
    await page.waitForSelector('#cal-values');
    const cal = await page.evaluate(() => { const c = window.magcalApp.session.calibration; return { K: c.K, b: c.b, azimuthOffset: c.azimuthOffset, report: { outputRadius: c.report.outputRadius } }; });
    assert.ok(cal.azimuthOffset, 'the simulated rig has an azimuth offset');

    // Live check: a new turn of the same device at 90°, with an encoder column (truth + a 12.5° mounting offset).
    const turn = m.simulate({ seed: 34, azimuthsDeg: [90] });
    assert.deepEqual(turn.truth, sim.truth, 'the same simulated device');
    const live = turn.sets[0];
    await page.fill('#live-ref', 'enc');
    await page.fill('#live-heading', '90');
    await page.click('#live-start');
    await page.waitForSelector('#live-panel[data-running="true"]');
    let text = 't,x,y,enc\n';
    for (let i = 0; i < live.x.length; i++) text += `${live.t[i]},${live.x[i]},${live.y[i]},${live.trueRollDeg[i] + 12.5}\n`;
    await push(text, 9);
    await page.waitForFunction((n) => Number(document.querySelector('#live-values').dataset.n) === n, live.x.length, { timeout: 20_000 });
    await page.waitForFunction(() => Number(document.querySelector('#live-card').dataset.samples) >= 300, null, { timeout: 10_000 });
    const got = await page.evaluate((n) => window.magcalApp.live.recent(n), live.x.length);
    // The page's rolls are the core's apply(), exactly.
    const want = m.apply(cal, live.x, live.y);
    const wantHead = m.apply(cal, live.x, live.y, { headingDeg: 90 });
    assert.deepEqual(got.roll, [...want.rollDeg]);
    assert.deepEqual(got.head, [...wantHead.rollDeg]);
    // Against the simulated truth: a constant zero (the calibration cannot know the sensor's zero), then within 0.5°.
    const errs = got.head.map((r, i) => wrap(r - live.trueRollDeg[i]));
    const zero = circMean(errs);
    const worst = Math.max(...errs.map((e) => Math.abs(wrap(e - zero))));
    console.log(`# live check: ${got.roll.length} samples, heading-corrected roll vs truth: zero ${zero.toFixed(3)} deg, largest error after it ${worst.toFixed(3)} deg`);
    assert.ok(worst < 0.5, `live roll within 0.5 deg of the truth (largest ${worst})`);
    // The radius against the one captured at the same azimuth (the horizontal field differs with the azimuth).
    const radius = got.radius.reduce((a, r) => a + r, 0) / got.radius.length;
    const expected = Number(await page.getAttribute('#live-values', 'data-expected-radius'));
    const at90 = m.apply(cal, sim.sets[2].x, sim.sets[2].y, { headingDeg: 90 });
    assert.ok(Math.abs(expected - at90.x.reduce((a, x, i) => a + Math.hypot(x, at90.y[i]), 0) / at90.x.length) < 1e-9 * expected, 'expected radius: the 90° capture\'s');
    assert.ok(Math.abs(radius / expected - 1) < 0.01, `calibrated radius ${radius} vs ${expected}`);
    assert.match(await page.textContent('#live-radius'), /^[\d.]+ counts \(expected [\d.]+ counts, as captured at 90°; /);
    // The deviation card is verify()'s (what magcal verify prints) on these samples.
    const card = await page.evaluate(() => { const c = window.magcalApp.live.card(); return { samples: c.samples, rms: c.overall.rmsDeg, mean: c.overall.meanDeg }; });
    assert.ok(Math.abs(wrap(card.mean - (zero - 12.5))) < 0.05, `mounting offset ${card.mean} vs ${zero - 12.5}`);
    assert.ok(card.rms < 0.25, `live RMS error ${card.rms}`);
    assert.ok(Math.abs(Number(await page.getAttribute('#live-values', 'data-error'))) < 0.5, 'the last live error');
    await page.locator('#live-panel').screenshot({ path: `${OUT}40-live-check.png` });

    // Send to the device: a packet corrupted on the way is refused and reported; the next one is stored and read back.
    await page.evaluate(() => { window.__serialMock.device.corruptNext = true; });
    await page.click('#send-open');
    await page.waitForSelector('#send-dialog[open]');
    await page.fill('#send-id', 'board-17');
    const set = enc.encodeSet(cal, { id: 'board-17' });
    assert.equal(await page.textContent('#send-packet'), set.line, 'the dialog shows the bytes the package encodes');
    await page.screenshot({ path: `${OUT}41-send-dialog.png` });
    await page.click('#send-go');
    await page.waitForSelector('#send-dialog[data-outcome="failed-CRC"]', { timeout: 10_000 });
    assert.match(await page.textContent('#send-result'), /Not stored: the device refused the calibration: NAK CRC, the checksum does not match the line .*; nothing was stored\./);
    await page.screenshot({ path: `${OUT}42-send-refused.png` });
    await page.click('#send-go');
    await page.waitForSelector('#send-dialog[data-outcome="ok"]', { timeout: 10_000 });
    assert.match(await page.textContent('#send-result'), /^Stored on the device as board-17 and read back equal/);
    await page.screenshot({ path: `${OUT}43-send-stored.png` });
    const dev = await page.evaluate(() => ({ written: window.__serialMock.device.written, replies: window.__serialMock.device.replies, stored: window.__serialMock.device.stored }));
    const bytes = Buffer.from(dev.written).toString('latin1');
    // Each Send reads the device's calibration first (GET; it holds none), then SETs; the stored one is read back.
    assert.equal(bytes, enc.encodeGet() + set.line + enc.encodeGet() + set.line + enc.encodeGet(), 'the page sent exactly GET, the encoder\'s SET, GET, SET and GET');
    assert.deepEqual(dev.replies.slice(0, 4), [enc.frame('MAGCAL,1,NAK,EMPTY'), enc.frame('MAGCAL,1,NAK,CRC'), enc.frame('MAGCAL,1,NAK,EMPTY'), enc.frame(`MAGCAL,1,ACK,board-17,${set.crc}`)]);
    // The C reference receiver answers the same bytes as the simulated device.
    const rx = cReceiver();
    if (rx) {
      const corrupted = set.line.slice(0, 40) + String.fromCharCode(set.line.charCodeAt(40) ^ 4) + set.line.slice(41);
      const r = spawnSync(rx, ['--pipe'], { input: corrupted + set.line + enc.encodeGet(), encoding: 'latin1' });
      const lines = r.stdout.split('\n').filter(Boolean).map((l) => `${l}\n`);
      assert.deepEqual(lines.slice(0, 2), [dev.replies[1], dev.replies[3]], 'C receiver: NAK CRC, then the same ACK');
      const back = enc.checkReadBack(enc.parseLine(lines[2]), set);
      assert.ok(back.ok, back.problems.join('; '));
      console.log('# the C receiver (examples/firmware) gave the same NAK and ACK bytes and an equal read-back');
    } else console.log('# the C receiver is not built (ctest -R firmware builds it): its byte check is skipped');
    await page.click('#send-close');

    // The C header carries the guard, the offset and the provenance.
    await page.waitForFunction(() => document.querySelector('#export-header').textContent.length > 0, null, { timeout: 10_000 });
    const header = await page.textContent('#export-header');
    assert.match(header, /^#ifndef MAGCAL_CALIBRATION_H/);
    assert.match(header, new RegExp(`#define MAGCAL_CALIBRATION_ID "${enc.calibrationId(cal)}"`));
    assert.match(header, /#define MAGCAL_HAS_AZIMUTH_OFFSET 1/);

    // Offline: the page loaded once comes back without the server, and calibrates.
    await context.setOffline(true);
    await page.reload();
    await page.waitForSelector('body[data-ready="true"]', { timeout: 20_000 });
    await page.waitForSelector('#restore', { state: 'visible' });
    await page.click('#restore-yes');
    // The restore runs in steps (an azimuth per task): done when the body says so.
    await page.waitForFunction(() => document.body.dataset.restore === 'restored');
    await page.keyboard.press('c');
    await page.waitForFunction(() => /Calibrated from/.test(document.querySelector('#action-status').textContent), null, { timeout: 30_000 });
    await page.screenshot({ path: `${OUT}44-offline.png` });
    await context.setOffline(false);
    assert.deepEqual(errors.filter((e) => !/ERR_INTERNET_DISCONNECTED/.test(e)), []);
  } finally {
    await context.close();
  }
});

test('static build (magcal app --build) from a plain static server, offline after one load', { timeout: 120_000 }, async () => {
  const dir = join(work, 'static');
  execFileSync(process.execPath, [join(installed, 'bin/magcal.js'), 'app', '--build', dir], { encoding: 'utf8' });
  for (const f of ['index.html', 'app/index.html', 'app/sw.js', 'src/index.web.js', 'src/device/index.js', 'dist/magcal_wasm.wasm', 'dist/magcal_sim.mjs', 'package.json'])
    assert.ok(existsSync(join(dir, f)), `${f} in the static build`);
  assert.ok(!existsSync(join(dir, 'src/cli')), 'no CLI in the static build');
  const py = await serve('python3', ['-u', '-m', 'http.server', '--bind', '127.0.0.1', '0'], dir, /Serving HTTP on 127\.0\.0\.1 port (\d+)/);
  const url = `http://127.0.0.1:${py.url}/`;
  const context = await browser.newContext();
  await context.addInitScript({ path: here('./mock-serial.js') });
  const page = await context.newPage();
  try {
    await page.goto(url);
    await page.waitForSelector('body[data-ready="true"]');
    await page.waitForFunction(() => document.body.dataset.offline === 'ready', null, { timeout: 30_000 });
    await py.stop();
    await context.setOffline(true);
    await page.reload();
    await page.waitForSelector('body[data-ready="true"]', { timeout: 20_000 });
    // The wasm works offline, the simulator's module (loaded on demand, so
    // the service worker must have cached it) included.
    assert.ok(await page.evaluate(async () => {
      await window.magcalApp.magcal.loadSimulator();
      return window.magcalApp.magcal.simulate({ seed: 1 }).sets.length === 8;
    }));
  } finally {
    await context.close();
    await py.stop();
  }
  assert.ok((await stat(`${OUT}40-live-check.png`)).size > 5000);
});
