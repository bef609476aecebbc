// The page at the rig bench (issue 33): nothing silently wrong. A device
// without a header, a wrong baud rate, a complete set that keeps growing,
// the bundled device-format files, a capture over the session's cap. Each
// test fails on the page before issue 33 (MAGCAL_APP_ROOT can serve it).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { readFile, writeFile, stat, rm } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join, basename } from 'node:path';
import { pathToFileURL } from 'node:url';
import { launch, OUT, here, sessionInfo, samplesAt, importFile, chunks } from './helpers.mjs';

const js = process.env.MAGCAL_JS ? pathToFileURL(`${process.env.MAGCAL_JS}/`).href : new URL('../../js/', import.meta.url).href;
const { createMagcal } = await import(new URL('src/index.node.js', js));
const m = await createMagcal({ simulator: 'atStart' });
const sim = m.simulate({ seed: 33 });
const AZ8 = [0, 45, 90, 135, 180, 225, 270, 315];

/** Lines "t_ms,x,y" of set k, samples [from, to), time stamps in ms as a logger prints them. */
const tLines = (k, from, to, t0 = 100_000) => Array.from({ length: to - from }, (_, j) => {
  const i = from + j;
  return `${t0 + 10 * i},${sim.sets[k].x[i]},${sim.sets[k].y[i]}\n`;
}).join('');


let env;
before(async () => {
  env = await launch();
});
after(async () => {
  await env?.close();
});

const push = (page, str, seed) => page.evaluate((c) => window.__serialMock.push(c, 1), chunks(str, seed));
const status = (page) => page.evaluate(() => {
  const el = document.querySelector('#source-status');
  return { text: el.textContent, kind: el.dataset.kind, state: el.dataset.state, cls: el.className };
});

/** axe-core's violations on the page as it is now (as app.test.mjs). */
async function axe(page) {
  if (!(await page.evaluate(() => 'axe' in window))) await page.addScriptTag({ path: here('./node_modules/axe-core/axe.min.js') });
  const r = await page.evaluate(() => window.axe.run(document, { resultTypes: ['violations'] }));
  return r.violations.map((v) => `${v.id} (${v.impact}): ${v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join(' | ')}`);
}

async function connect(page) {
  await page.click('#connect');
  await page.waitForFunction(() => window.__serialMock.current?.readable);
}

test('header-less "t,x,y" device (header printed before the port opened): held until the columns are confirmed, then every line recorded at one azimuth', async () => {
  const { page, context, errors } = await env.open();
  try {
    await connect(page);
    // Opened mid-line: the first bytes are the tail of a line; then 360 lines, no header.
    await push(page, `5,-812.5\n${tLines(0, 0, 360)}`, 3);
    await page.waitForSelector('#readout-columns:not([hidden])', { timeout: 10_000 });
    const st = await status(page);
    assert.equal(st.state, 'columns-needed', st.text);
    assert.notEqual(st.kind, 'ok', 'the status is not green while the columns are a guess');
    assert.match(st.text, /3 columns and no header: nothing is recorded until you confirm/);
    // Nothing went into the session: before, 60 lines made 67 azimuths up to 590°.
    let info = await sessionInfo(page);
    assert.equal(info.total, 0, 'no sample recorded with unconfirmed columns');
    assert.deepEqual(info.azimuths, AZ8);
    // The readout: the device's last lines, what is kept, and the guess (time, x, y; no azimuth).
    const lines = await page.textContent('#readout-lines');
    assert.ok(lines.trim().endsWith(tLines(0, 359, 360).trim()), lines);
    assert.match(await page.textContent('#readout-values'), /Waiting for the columns: \d+ lines received and kept .*none recorded yet/);
    assert.deepEqual(await page.evaluate(() => ['col-x', 'col-y', 'col-azimuth', 'col-time'].map((id) => document.getElementById(id).value)), ['1', '2', '-1', '0']);
    // Column 0 chosen as the azimuth is called out as a time.
    await page.selectOption('#col-azimuth', '0');
    assert.match(await page.textContent('#columns-warning'), /Column 0 counts up like a time or a counter/);
    await page.selectOption('#col-azimuth', '-1');
    assert.equal(await page.textContent('#columns-warning'), '');
    await page.screenshot({ path: `${OUT}50-readout-columns.png`, fullPage: true });
    assert.deepEqual(await axe(page), [], 'axe-core: the raw readout with its column pickers');
    await page.click('#columns-use');
    await page.waitForFunction(() => document.querySelector('#source-status').dataset.state === 'columns-confirmed');
    assert.match(await page.textContent('#source-status'), /x = column 1, y = column 2, no azimuth column .*time = column 0; 360 kept samples recorded/);
    info = await sessionInfo(page);
    assert.equal(info.total, 360);
    assert.deepEqual(info.azimuths, AZ8, 'no bogus azimuths');
    assert.deepEqual(await samplesAt(page, 0), { x: [...sim.sets[0].x], y: [...sim.sets[0].y] }, 'every held line recorded, bit for bit');
    const t = await page.evaluate(() => [...window.magcalApp.session.samples(0).t].slice(0, 3));
    assert.deepEqual(t, [100_000, 100_010, 100_020], 'column 0 is the time');
    // Live from now on, with the sample rate in the readout.
    await page.click('#next');
    await push(page, tLines(1, 0, 360), 4);
    await page.waitForFunction(() => window.magcalApp.session.set(45).count === 360);
    assert.match(await page.textContent('#readout-values'), /Last sample: x -?[\d.]+, y -?[\d.]+, time 103590 .*720 samples recorded from this port, [\d.]+ samples\/s/);
    await page.screenshot({ path: `${OUT}51-readout-live.png`, fullPage: true });
    assert.deepEqual(await page.evaluate(() => [document.getElementById('xcol').value, document.getElementById('ycol').value, document.getElementById('azcol').value, document.getElementById('tcol').value]), ['1', '2', 'none', '0'], 'the choice is kept for the next connection');
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('a header glued to line noise is no header: the stream is held, not read as azimuth,x,y', async () => {
  const { page, context, errors } = await env.open();
  try {
    await connect(page);
    await push(page, `\n\u0000\u0003xx t,x,y\n${tLines(2, 0, 60)}`, 6);
    await page.waitForSelector('#readout-columns:not([hidden])', { timeout: 10_000 });
    assert.equal((await sessionInfo(page)).total, 0);
    assert.deepEqual((await sessionInfo(page)).azimuths, AZ8);
    await page.click('#columns-use');
    await page.waitForFunction(() => window.magcalApp.session.totalSamples === 60);
    assert.deepEqual((await sessionInfo(page)).azimuths, AZ8);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('a wrong baud rate (bytes that are no text) turns the status red, naming the baud rate', async () => {
  const { page, context, errors } = await env.open();
  try {
    await page.selectOption('#baud', '9600');
    await connect(page);
    // What a 115200 baud device looks like read at 9600: bytes of any value, few newlines.
    let s = 17;
    const junk = new Uint8Array(6000).map((_, i) => {
      s = (s * 1103515245 + 12345) % 2147483648;
      return i % 97 === 96 ? 10 : s % 256;
    });
    await push(page, junk, 8);
    await page.waitForFunction(() => document.querySelector('#source-status').dataset.state === 'unreadable', null, { timeout: 10_000 });
    const st = await status(page);
    assert.equal(st.kind, 'error');
    assert.match(st.text, /Connected at 9600 baud, but \d+ lines of \d+ could not be read.*is the baud rate right/);
    assert.equal((await sessionInfo(page)).total, 0);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('a complete set that keeps growing (the carrier moved on, N not pressed) is called out', async () => {
  const { page, context, errors } = await env.open();
  try {
    await connect(page);
    await push(page, `t,x,y\n${tLines(0, 0, 360)}`, 9);
    await page.waitForFunction(() => Number(document.querySelector('#coverage-body tr[data-az="0"]')?.dataset.turns) >= 1, null, { timeout: 10_000 });
    assert.equal((await status(page)).kind, 'ok');
    // 200 samples of the next heading, still at 0°.
    await push(page, tLines(1, 0, 200, 200_000), 10);
    await page.waitForFunction(() => document.querySelector('#source-status').dataset.state === 'grown', null, { timeout: 10_000 });
    const st = await status(page);
    assert.equal(st.kind, 'warn');
    const [, at, extra] = st.text.match(/^0° had a complete turn at (\d+) samples and has gained (\d+) samples since: if the carrier is at another heading now, press N/).map(Number);
    assert.ok(at >= 340 && at <= 370, `the turn seen at ${at} samples`);
    // Said once the gain passes a quarter of the turn (the 200 samples keep coming after).
    assert.ok(extra > at / 4 && extra <= 200, `${extra} samples after it`);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

// The native CLI's counts for the bundled device-format files (its --json).
const CLI = process.env.MAGCAL_CLI ?? here('../../build/bin/magcal');
function cliCounts(file, args = []) {
  if (!existsSync(CLI)) return null;
  const doc = JSON.parse(execFileSync(CLI, ['calibrate', here(`../../examples/data/${file}`), ...args, '--json'], { encoding: 'utf8' }));
  return doc.report.azimuths.map((a) => ({ label: a.label, samples: a.samples }));
}
const COMPASS = ['north', 'northeast', 'east', 'southeast', 'south', 'southwest', 'west', 'northwest'];
const perAzimuth = (page) => page.evaluate(() => Object.fromEntries(window.magcalApp.session.azimuthsDeg.map((a) => [a, window.magcalApp.session.set(a).count])));

test('examples/data/labelled-keyvalue.txt imports with the CLI\'s counts: one set per label, headings unknown as in the CLI', async () => {
  const { page, context, errors } = await env.open();
  try {
    const status = await importFile(page, 'labelled-keyvalue.txt', { path: here('../../examples/data/labelled-keyvalue.txt') }, {
      before: async () => {
        assert.match(await page.textContent('#import-warning'), /labels, one set each, in the log's order on the azimuth list, headings unknown \(as magcal calibrate\): north \(slot 0°\), northeast \(slot 45°\), .*west \(slot 270°\) \(the labels of the first part of the file/);
        assert.deepEqual(await page.evaluate(() => ['map-x', 'map-y', 'map-azimuth', 'map-time'].map((id) => document.getElementById(id).selectedOptions[0].textContent)), ['mx (1)', 'my (2)', 'heading (0)', 't (3)']);
        assert.match(await page.textContent('#import-confirm'), /^Import about 9\d\d samples$/);
        await page.screenshot({ path: `${OUT}52-import-keyvalue.png` });
      },
    });
    assert.match(status, /^Imported 960 samples from labelled-keyvalue\.txt at 8 azimuths \(labels, placed in the log's order on the azimuth list, headings unknown \(as magcal calibrate\)\)/);
    const got = await perAzimuth(page);
    const want = cliCounts('labelled-keyvalue.txt');
    if (want) {
      assert.deepEqual(want.map((w) => w.label), COMPASS);
      assert.deepEqual(want.map((w, k) => got[45 * k]), want.map((w) => w.samples), 'the page holds the CLI\'s samples per label');
      console.log(`# CLI per label: ${want.map((w) => `${w.label} ${w.samples}`).join(', ')}`);
    } else console.log(`# ${CLI} not built: compared with the README's 8 x 120 only`);
    assert.deepEqual(Object.values(got), Array(8).fill(120));
    const s0 = await samplesAt(page, 0);
    assert.deepEqual([s0.x[0], s0.y[0]], [1802, 1138], 'line 1 of the file at north');
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('examples/data/motioncal-raw.txt: mx, my read, the accelerometer\'s az is no azimuth, and "split into turns" gives the CLI\'s --sets turns', async () => {
  const { page, context, errors } = await env.open();
  try {
    const status = await importFile(page, 'motioncal-raw.txt', { path: here('../../examples/data/motioncal-raw.txt') }, {
      before: async () => {
        assert.deepEqual(await page.evaluate(() => ['map-x', 'map-y', 'map-azimuth'].map((id) => document.getElementById(id).selectedOptions[0].textContent)), ['mx (6)', 'my (7)', 'none']);
        assert.ok(await page.isVisible('#import-split'), 'the turn splitter is offered for a log without an azimuth');
        await page.check('#import-split');
        await page.screenshot({ path: `${OUT}53-import-motioncal-turns.png` });
        assert.deepEqual(await axe(page), [], 'axe-core: the import of Raw: lines with Split into turns');
      },
    });
    assert.match(status, /^Imported 960 samples from motioncal-raw\.txt at 8 azimuths \(split into turns, placed in the log's order on the azimuth list, headings unknown \(as magcal calibrate\)\)/);
    const got = await perAzimuth(page);
    assert.ok(!Object.keys(got).includes('8190'), 'no set at the accelerometer\'s 8190');
    const want = cliCounts('motioncal-raw.txt', ['--sets', 'turns']);
    if (want) {
      assert.deepEqual(want.map((w) => w.label), Array.from({ length: 8 }, (_, k) => `turn ${k + 1}`));
      assert.deepEqual(AZ8.map((a) => got[a]), want.map((w) => w.samples), 'turn k at the k-th azimuth, with the CLI\'s count');
      console.log(`# CLI --sets turns: ${want.map((w) => `${w.label} ${w.samples}`).join(', ')}`);
    }
    assert.deepEqual(AZ8.map((a) => got[a]), Array(8).fill(120));
    const s0 = await samplesAt(page, 0);
    assert.deepEqual([s0.x[0], s0.y[0]], [1802, 1138], 'mx, my of the first Raw: line');
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

// The page's caps take 8 x 440,000 now (500,000 per azimuth, 4,000,000 in
// all): ?cap=1000000 puts the session at the cap the 50 MB capture of the
// issue was cut by, so that the offer to decimate is tried at that size.
test('a capture over the caps (8 x 440,000 samples, 50 MB, ?cap=1000000): per azimuth what was kept and what not, decimated evenly instead of cut', { timeout: 240_000 }, async () => {
  const N = 440_000;
  const big = m.simulate({ seed: 2, samplesPerTurn: N, turnsPerAzimuth: 1 });
  const path = join(tmpdir(), `magcal-bench-${process.pid}.csv`);
  const parts = ['azimuth_deg,x,y\n'];
  for (const s of big.sets) {
    const rows = new Array(N);
    for (let i = 0; i < N; i++) rows[i] = `${s.azimuthDeg},${s.x[i]},${s.y[i]}`;
    parts.push(`${rows.join('\n')}\n`);
  }
  await writeFile(path, parts.join(''));
  const bytes = (await stat(path)).size;
  const { page, context, errors } = await env.open({ query: '?cap=1000000' });
  try {
    await page.setInputFiles('#import', path);
    await page.waitForSelector('#import-dialog[open]', { timeout: 20_000 });
    assert.match(await page.textContent('#import-warning'), /offers to decimate evenly instead of cutting/);
    await page.click('#import-confirm');
    await page.waitForSelector('#fit-dialog[open]', { timeout: 180_000 });
    const rows = await page.$$eval('#fit-table tbody tr', (trs) => trs.map((tr) => [...tr.cells].map((c) => c.textContent)));
    // 1,000,000 in all shared by 8 azimuths: 125,000 each, 315,000 each left out.
    assert.deepEqual(rows, AZ8.map((a) => [`${a}°`, '440,000', '125,000', '315,000', 'every 3.52th']));
    assert.match(await page.textContent('#fit-text'), /brings 3,520,000 samples; .* so 1,000,000 samples fit and 2,520,000 samples would not/);
    await page.screenshot({ path: `${OUT}54-fit-dialog.png` });
    assert.deepEqual(await axe(page), [], 'axe-core: the fit dialog');
    await page.click('#fit-decimate');
    await page.waitForFunction(() => document.querySelector('#source-status').dataset.state === 'imported' && !document.querySelector('#import-run:not([hidden])'), null, { timeout: 120_000 });
    const st = await status(page);
    assert.equal(st.kind, 'warn', 'not green: samples were left out');
    assert.match(st.text, /^Imported 1,000,000 samples from magcal-bench-\d+\.csv at the azimuths of its rows\. 2,520,000 samples of 3,520,000 did not fit under the session's caps \(500,000 per azimuth, 1,000,000 in all\) and were left out, evenly spread \(decimated\): 0° kept 125,000 of 440,000, 45° kept 125,000 of 440,000, .*315° kept 125,000 of 440,000\.$/);
    const kept = await page.$$eval('#import-kept tbody tr', (trs) => trs.map((tr) => [Number(tr.dataset.az), Number(tr.dataset.n), Number(tr.dataset.kept)]));
    assert.deepEqual(kept, AZ8.map((a) => [a, N, 125_000]));
    assert.deepEqual(Object.values(await perAzimuth(page)), Array(8).fill(125_000));
    // Evenly: kept sample k is the file's sample floor(k * 440000 / 125000) at that azimuth.
    const picks = await page.evaluate(() => { const s = window.magcalApp.session.set(270); const x = s.x.view(); return [x[0], x[1], x[2], x[62_500], x[124_999]]; });
    const at = (k) => big.sets[6].x[Math.floor((k * N) / 125_000)];
    assert.deepEqual(picks, [at(0), at(1), at(2), at(62_500), at(124_999)]);
    await page.screenshot({ path: `${OUT}55-import-kept.png`, fullPage: true });
    console.log(`# ${bytes} bytes, 3,520,000 samples: 125,000 kept and 315,000 left out at each of 8 azimuths (decimated)`);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
    await rm(path, { force: true });
  }
});

/** A calibrated page: the bundled capture imported and calibrated (2,880 samples). */
async function calibratedPage() {
  const opened = await env.open();
  await importFile(opened.page, 'capture.csv', { path: here('../../examples/data/capture.csv') });
  await opened.page.keyboard.press('c');
  await opened.page.waitForSelector('#cal-values', { timeout: 30_000 });
  return opened;
}

test('Send and read-back without Connect (nothing recorded), the device\'s calibration shown before it is overwritten, a lost ACK resolved by the read-back', { timeout: 120_000 }, async () => {
  const { page, context, errors } = await calibratedPage();
  try {
    const before = await sessionInfo(page);
    assert.equal(before.total, 2880);
    // No Connect: Send picks a port for the exchange only.
    await page.click('#send-open');
    await page.fill('#send-id', 'bench-1');
    await page.click('#send-go');
    await page.waitForSelector('#send-dialog[data-outcome="ok"]', { timeout: 10_000 });
    assert.match(await page.textContent('#send-result'), /^Stored on the device as bench-1 and read back equal/);
    assert.equal(await page.evaluate(() => window.__serialMock.ports.length), 1);
    // The device keeps printing samples: nothing is recorded, the calibration stays current.
    assert.deepEqual(await sessionInfo(page), before);
    assert.equal(await page.evaluate(() => window.magcalApp.session.calibrationCurrent), true);
    assert.equal(await page.isDisabled('#disconnect'), true, 'no capture was started');

    // Read-back only: GET, nothing written to the store.
    const storedBefore = await page.evaluate(() => JSON.stringify(window.__serialMock.device.stored));
    await page.click('#send-read');
    await page.waitForSelector('#send-dialog[data-outcome="read"]', { timeout: 10_000 });
    assert.match(await page.textContent('#send-result'), /^Read back: the device holds bench-1 \([0-9A-F]{8}\)\.$/);
    assert.equal(await page.evaluate(() => JSON.stringify(window.__serialMock.device.stored)), storedBefore);
    const k00 = await page.textContent('#send-compare-table tbody tr:first-child td');
    const K = JSON.parse(await page.getAttribute('#cal-values', 'data-k'));
    assert.ok(Math.abs(Number(k00) - K[0][0]) <= 1e-12 * Math.abs(K[0][0]), `K00 on the device ${k00}, calibration ${K[0][0]}`);

    // Another id: the old one is shown beside the new and replaced only on confirmation.
    await page.fill('#send-id', 'bench-2');
    await page.click('#send-go');
    await page.waitForSelector('#send-dialog[data-outcome="confirm"]', { timeout: 10_000 });
    assert.match(await page.textContent('#send-result'), /The device holds bench-1: it will be overwritten/);
    assert.match(await page.textContent('#send-compare-table thead'), /on the device \(bench-1\).*new \(bench-2\)/);
    assert.equal(await page.evaluate(() => window.__serialMock.device.stored.id), 'bench-1', 'nothing overwritten before the confirmation');
    await page.screenshot({ path: `${OUT}56-send-compare.png` });
    assert.deepEqual(await axe(page), [], 'axe-core: Send with the device\'s calibration beside the new one');
    // The ACK of this SET is lost: the read-back shows it was stored.
    await page.evaluate(() => { window.__serialMock.device.dropAck = true; });
    await page.click('#send-go');
    await page.waitForSelector('#send-dialog[data-outcome="ok-ack-lost"]', { timeout: 15_000 });
    assert.match(await page.textContent('#send-result'), /^Stored on the device as bench-2: the acknowledgement was lost, and the read-back equals what was sent\.$/);
    assert.equal(await page.evaluate(() => window.__serialMock.device.dropped.length), 1);
    assert.equal(await page.evaluate(() => window.__serialMock.device.stored.id), 'bench-2');
    await page.screenshot({ path: `${OUT}57-send-ack-lost.png` });
    await page.click('#send-close');
    assert.deepEqual(await sessionInfo(page), before, 'Send and read-back recorded nothing');
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('"Stop recording at a full turn" pauses the capture (samples counted, not recorded) until N; Pause/Resume by hand', async () => {
  const { page, context, errors } = await env.open();
  try {
    await page.check('#stop-at-turn');
    await connect(page);
    await push(page, `t,x,y\n${tLines(0, 0, 360)}`, 11);
    await page.waitForFunction(() => document.querySelector('#source-status').dataset.state === 'paused', null, { timeout: 10_000 });
    const atTurn = (await sessionInfo(page)).total;
    assert.ok(atTurn >= 340 && atTurn <= 360, `recorded up to the full turn: ${atTurn}`);
    // The carrier is moved to the next heading before N: those 200 samples are not recorded at 0°.
    await push(page, tLines(1, 0, 200, 200_000), 12);
    await page.waitForTimeout(300);
    assert.equal((await sessionInfo(page)).total, atTurn, 'nothing recorded while paused');
    assert.match(await page.textContent('#readout-values'), /^Paused: \d+ samples read since and not recorded/);
    assert.match(await page.textContent('#action-status'), /Turn 1 complete at 0° — press N for the next azimuth \(still needed: 45°, .*315°\)/);
    await page.click('#next');
    await page.waitForFunction(() => document.querySelector('#source-status').dataset.state === 'recording');
    assert.match(await page.textContent('#source-status'), /^Recording at 45°; \d+ samples read while paused were not recorded\.$/);
    const skipped = Number((await page.textContent('#source-status')).match(/; (\d+) samples/)[1]);
    assert.equal(skipped, 200 + 360 - atTurn, 'every sample read while paused is counted');
    await push(page, tLines(1, 200, 260, 200_000), 13);
    await page.waitForFunction(() => window.magcalApp.session.set(45).count === 60);
    // By hand.
    await page.click('#pause');
    await page.waitForFunction(() => document.querySelector('#source-status').dataset.state === 'paused');
    await push(page, tLines(1, 260, 300, 200_000), 14);
    await page.waitForTimeout(200);
    assert.equal(await page.evaluate(() => window.magcalApp.session.set(45).count), 60);
    await page.click('#pause');
    await push(page, tLines(1, 300, 360, 200_000), 15);
    await page.waitForFunction(() => window.magcalApp.session.set(45).count === 120);
    assert.equal(await page.evaluate(() => window.magcalApp.session.set(0).count), atTurn, '0° kept only its own turn');
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('two tabs: one writes the stored session, the other says so and saves nothing until it takes over (the first is then told)', { timeout: 120_000 }, async () => {
  const { page: a, context, errors } = await env.open();
  try {
    await importFile(a, 'capture.csv', { path: here('../../examples/data/capture.csv') });
    await a.waitForFunction(() => document.querySelector('#save-status').dataset.samples === '2880');
    const storedA = await a.evaluate(() => localStorage.getItem('magcal.session'));
    // A second tab of the same browser profile.
    const b = await context.newPage();
    b.on('pageerror', (e) => errors.push(`pageerror b: ${e.message}`));
    await b.goto(a.url());
    await b.waitForSelector('body[data-ready="true"]');
    assert.equal(await b.isVisible('#restore'), false, 'no restore offer in the tab that does not write');
    assert.match(await b.textContent('#save-status'), /^Another tab of this page is saving its session in this browser: this tab's samples are NOT saved here/);
    assert.equal(await b.isVisible('#save-takeover'), true);
    await b.screenshot({ path: `${OUT}58-second-tab.png` });
    // Tab b captures: the stored session stays tab a's.
    await importFile(b, 'rig-session.csv', { path: here('../../examples/data/rig-session.csv') });
    await b.waitForTimeout(800);
    assert.equal(await b.evaluate(() => localStorage.getItem('magcal.session')), storedA, 'tab b did not save over tab a');
    // Tab a goes on saving its own.
    await a.click('#coverage-body tr[data-az="45"] button.redo');
    await a.waitForFunction(() => document.querySelector('#save-status').dataset.samples === '2520');
    // Tab b takes over: it saves its session, tab a is told and stops.
    await b.click('#save-takeover');
    await b.waitForFunction(() => document.querySelector('#save-status').dataset.ok === 'true');
    const nB = await b.evaluate(() => window.magcalApp.session.totalSamples);
    assert.equal(await b.evaluate(() => JSON.parse(localStorage.getItem('magcal.session')).totalSamples), nB);
    await a.waitForFunction(() => /^Another tab took over saving/.test(document.querySelector('#save-status').textContent));
    await a.click('#coverage-body tr[data-az="90"] button.redo');
    await a.waitForTimeout(800);
    assert.equal(await a.evaluate(() => JSON.parse(localStorage.getItem('magcal.session')).totalSamples), nB, 'tab a no longer saves');
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('exported samples (CSV) and the exported session (JSON) are read by the native and the Node CLI with the page\'s K and b', { timeout: 120_000 }, async () => {
  const { page, context, errors } = await calibratedPage();
  try {
    const K = JSON.parse(await page.getAttribute('#cal-values', 'data-k'));
    const b = JSON.parse(await page.getAttribute('#cal-values', 'data-b'));
    const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#export-csv')]);
    const csvPath = join(tmpdir(), `magcal-bench-export-${process.pid}.csv`);
    await dl.saveAs(csvPath);
    const [dj] = await Promise.all([page.waitForEvent('download'), page.click('#export-session')]);
    const jsonPath = join(tmpdir(), `magcal-bench-export-${process.pid}.json`);
    await dj.saveAs(jsonPath);
    const rel = (a, w) => Math.abs(a - w) / Math.max(Math.abs(w), 1e-300);
    const nodeCli = (file) => JSON.parse(execFileSync(process.execPath, [here('../../js/bin/magcal.js'), 'calibrate', file, '--json'], { encoding: 'utf8' }));
    // The session document goes through the same C++ reader in both CLIs (cli/session_input.cpp).
    const runs = [['Node CLI, CSV', nodeCli(csvPath)], ['Node CLI, session', nodeCli(jsonPath)]];
    if (existsSync(CLI)) {
      for (const [what, file] of [['CSV', csvPath], ['session', jsonPath]])
        runs.push([`native CLI, ${what}`, JSON.parse(execFileSync(CLI, ['calibrate', file, '--json'], { encoding: 'utf8' }))]);
    } else console.log(`# ${CLI} not built: the native CLI part is skipped`);
    for (const [who, doc] of runs) {
      assert.equal(doc.report.azimuths.reduce((n, a) => n + a.samples, 0), 2880, who);
      for (let i = 0; i < 2; i++) {
        assert.ok(rel(doc.b[i], b[i]) <= 1e-9, `${who}: b[${i}] ${doc.b[i]} vs the page's ${b[i]}`);
        for (let j = 0; j < 2; j++) assert.ok(rel(doc.K[i][j], K[i][j]) <= 1e-9, `${who}: K[${i}][${j}] ${doc.K[i][j]} vs ${K[i][j]}`);
      }
    }
    console.log(`# exported CSV and session: ${runs.map(([w]) => w).join(', ')} give the page's K and b (1e-9 relative)`);
    await rm(csvPath, { force: true });
    await rm(jsonPath, { force: true });
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('a session larger than localStorage holds (200,000 samples) is saved in IndexedDB and restores bit for bit', { timeout: 180_000 }, async () => {
  const big = m.simulate({ seed: 4, samplesPerTurn: 25_000, turnsPerAzimuth: 1 });
  const path = join(tmpdir(), `magcal-bench-200k-${process.pid}.csv`);
  await writeFile(path, `azimuth_deg,x,y\n${big.sets.map((s) => Array.from(s.x, (x, i) => `${s.azimuthDeg},${x},${s.y[i]}`).join('\n')).join('\n')}\n`);
  const { page, context, errors } = await env.open();
  try {
    await importFile(page, basename(path), { path });
    await page.waitForFunction(() => document.querySelector('#save-status').dataset.samples === '200000', null, { timeout: 60_000 });
    const saveLine = await page.textContent('#save-status');
    assert.match(saveLine, /^Session saved in this browser: 200,000 samples \(\d+ KiB, IndexedDB\)/, saveLine);
    const kib = Number(saveLine.match(/\((\d+) KiB/)[1]);
    assert.ok(kib * 1024 > 4_500_000, `${kib} KiB: more than localStorage's budget`);
    const before = await sessionInfo(page);
    await page.reload();
    await page.waitForSelector('#restore', { state: 'visible' });
    assert.match(await page.textContent('#restore-text'), /holds 200000 samples at 8 azimuths/);
    await page.click('#restore-yes');
    await page.waitForFunction(() => document.body.dataset.restore === 'restored', null, { timeout: 60_000 });
    assert.deepEqual(await sessionInfo(page), before, 'restored bit for bit (count and checksum)');
    console.log(`# 200,000 samples saved in IndexedDB (${kib} KiB) and restored`);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
    await rm(path, { force: true });
  }
});

test('an unreachable heading does not block Calibrate: calibrate from the complete azimuths, the rest named', { timeout: 120_000 }, async () => {
  const { page, context, errors } = await env.open();
  try {
    // The bundled capture without 270°.
    const text = (await readFile(here('../../examples/data/capture.csv'), 'utf8')).split('\n').filter((l) => !l.startsWith('270,')).join('\n');
    await importFile(page, 'capture-no-270.csv', text);
    await page.keyboard.press('c');
    await page.waitForFunction(() => /no complete turn yet at azimuth 270°/.test(document.querySelector('#action-status').textContent));
    assert.equal(await page.textContent('#calibrate-subset'), 'Calibrate without 270° (7 of 8)');
    await page.click('#calibrate-subset');
    await page.waitForSelector('#cal-values', { timeout: 30_000 });
    await page.waitForFunction(() => /^Calibrated from/.test(document.querySelector('#action-status').textContent));
    assert.match(await page.textContent('#action-status'), /^Calibrated from 2520 samples at 7 of 8 azimuths, without 270° \(no complete turn there\)\.$/);
    assert.equal(await page.locator('table.azimuth-report tbody tr').count(), 7);
    // The same numbers as calibrate() on those 7 sets.
    const rows = text.split('\n').slice(1).filter(Boolean).map((l) => l.split(',').map(Number));
    const by = new Map();
    for (const [a, x, y] of rows) { if (!by.has(a)) by.set(a, { azimuthDeg: a, x: [], y: [] }); by.get(a).x.push(x); by.get(a).y.push(y); }
    const want = m.calibrate([...by.values()].map((s) => ({ azimuthDeg: s.azimuthDeg, x: Float64Array.from(s.x), y: Float64Array.from(s.y) })));
    const b = JSON.parse(await page.getAttribute('#cal-values', 'data-b'));
    for (let i = 0; i < 2; i++) assert.ok(Math.abs(b[i] - want.b[i]) <= 1e-9 * Math.abs(want.b[i]), `b[${i}] ${b[i]} vs ${want.b[i]}`);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('undo is deeper than one step (three Redos and a New session undone in turn), and the toast reads on a 390 px phone', { timeout: 120_000 }, async () => {
  const { page, context, errors } = await env.open({ width: 390, height: 844 });
  try {
    await importFile(page, 'capture.csv', { path: here('../../examples/data/capture.csv') });
    const before = await sessionInfo(page);
    for (const a of [0, 45, 90]) await page.click(`#coverage-body tr[data-az="${a}"] button.redo`);
    await page.click('#new-session');
    await page.waitForFunction(() => window.magcalApp.session.totalSamples === 0);
    // The toast: one wide box, a few lines, not one letter per line.
    const box = await page.evaluate(() => {
      const t = document.getElementById('toast-text');
      const r = t.getBoundingClientRect();
      return { width: r.width, lines: Math.round(r.height / parseFloat(getComputedStyle(t).lineHeight)), toast: document.getElementById('toast').getBoundingClientRect().width };
    });
    assert.ok(box.toast >= 340 && box.lines <= 4, `toast ${Math.round(box.toast)} px wide, its text ${box.lines} lines (${Math.round(box.width)} px)`);
    await page.screenshot({ path: `${OUT}59-undo-toast-390.png` });
    assert.equal(await page.getAttribute('#undo-last', 'data-depth'), '4');
    await page.click('#undo');
    assert.equal((await sessionInfo(page)).total, 2880 - 3 * 360);
    // The toast is gone; the Capture section's button reaches the earlier steps.
    for (let k = 0; k < 3; k++) await page.click('#undo-last');
    const after = await sessionInfo(page);
    assert.deepEqual([after.total, after.sum, after.azimuths], [before.total, before.sum, before.azimuths], 'every step undone: the capture as imported (the current azimuth is the last redone one)');
    assert.equal(await page.isVisible('#undo-last'), false);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('1366 px: Redo stays on one line in every coverage row', async () => {
  const { page, context } = await env.open({ width: 1366, height: 900 });
  try {
    await importFile(page, 'capture.csv', { path: here('../../examples/data/capture.csv') });
    const heights = await page.$$eval('#coverage-body button.redo', (bs) => bs.map((b) => Math.round(b.getBoundingClientRect().height / parseFloat(getComputedStyle(b).lineHeight))));
    assert.deepEqual(heights, Array(8).fill(heights[0]));
    const lines = await page.$$eval('#coverage-body button.redo', (bs) => bs.map((b) => b.getClientRects().length && b.scrollHeight <= parseFloat(getComputedStyle(b).lineHeight) * 1.6 + parseFloat(getComputedStyle(b).paddingTop) * 2 + 2));
    assert.deepEqual(lines, Array(8).fill(true), 'Redo wraps');
  } finally {
    await context.close();
  }
});

test('the live check borrowing the port is not reported as "Port closed"', { timeout: 120_000 }, async () => {
  const { page, context, errors } = await calibratedPage();
  try {
    await connect(page);
    await push(page, `t,x,y\n${tLines(0, 0, 20)}`, 16);
    await page.waitForFunction(() => document.querySelector('#raw-readout').dataset.rate !== undefined && /20 samples recorded/.test(document.querySelector('#readout-values').textContent));
    await page.click('#live-start');
    await page.waitForFunction(() => document.querySelector('#source-status').dataset.state === 'lent', null, { timeout: 10_000 });
    assert.match(await page.textContent('#source-status'), /^The port is lent to the live check or Send to device: not recording meanwhile \(20 samples recorded from it so far\)/);
    assert.doesNotMatch(await page.textContent('#source-status'), /Port closed/);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('the report: grade bands from the core, PASS/FAIL against a limit, the CLI\'s full text (b stderr, offset model, drift), method controls', { timeout: 120_000 }, async () => {
  const { page, context, errors } = await calibratedPage();
  try {
    assert.equal(await page.textContent('#grade-bands'), 'A ≤ 0.25°, B ≤ 0.5°, C ≤ 1°, D ≤ 2°, E above (predicted roll error on new turns)');
    const err = await page.evaluate(() => window.magcalApp.session.calibration.report.predictedRollRmsDeg);
    // The bundled capture predicts about 1.55° (grade D): over a 1° limit.
    assert.equal(await page.getAttribute('#pass-fail', 'data-pass'), String(err <= 1));
    assert.equal(await page.textContent('#pass-fail'), `${err <= 1 ? 'PASS' : 'FAIL'}: predicted roll error ${err.toFixed(3)}° ${err <= 1 ? '≤' : '>'} the limit of 1°`);
    await page.fill('#pass-deg', '2');
    await page.dispatchEvent('#pass-deg', 'change');
    await page.waitForFunction(() => document.querySelector('#pass-fail')?.dataset.pass === 'true');
    // The text report is the core's, line for line what the CLI prints.
    const text = await page.textContent('#report-text');
    if (existsSync(CLI)) {
      const cli = execFileSync(CLI, ['calibrate', here('../../examples/data/capture.csv')], { encoding: 'utf8' });
      for (const start of ['K = ', 'b = ', 'centres on the azimuth-offset model', 'centres drifting during each set', 'predicted roll error:'])
        assert.equal(text.split('\n').find((l) => l.startsWith(start)), cli.split('\n').find((l) => l.startsWith(start)), start);
    }
    assert.match(text, /^b = .*stderr \[/m);
    await page.click('#report-text-details summary');
    assert.deepEqual(await axe(page), [], 'axe-core: the report with its controls and text');
    await page.screenshot({ path: `${OUT}60-report.png`, fullPage: true });
    // Method controls: mse, calibrated again, equals calibrate() with that method.
    await page.selectOption('#opt-method', 'mse');
    assert.match(await page.textContent('#action-status'), /method = mse: press C/);
    await page.keyboard.press('c');
    await page.waitForFunction(() => window.magcalApp.session.calibration.options.method === 'mse' && window.magcalApp.session.calibrationCurrent);
    const rows = (await readFile(here('../../examples/data/capture.csv'), 'utf8')).split('\n').slice(1).filter(Boolean).map((l) => l.split(',').map(Number));
    const by = new Map();
    for (const [a, x, y] of rows) { if (!by.has(a)) by.set(a, { x: [], y: [] }); by.get(a).x.push(x); by.get(a).y.push(y); }
    const want = m.calibrate([...by].map(([a, s]) => ({ azimuthDeg: a, x: Float64Array.from(s.x), y: Float64Array.from(s.y) })), { method: 'mse' });
    await page.waitForFunction(() => /mse/.test(document.querySelector('#report .metrics dd')?.textContent ?? ''));
    const b = JSON.parse(await page.getAttribute('#cal-values', 'data-b'));
    assert.deepEqual(b, want.b);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});
