// The page at the rig bench (issue 33): nothing silently wrong. A device
// without a header, a wrong baud rate, a complete set that keeps growing,
// the bundled device-format files, a capture over the session's cap. Each
// test fails on the page before issue 33 (MAGCAL_APP_ROOT can serve it).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { readFile } from 'node:fs/promises';
import { pathToFileURL } from 'node:url';
import { launch, OUT, here, sessionInfo, samplesAt, importFile } from './helpers.mjs';

const js = process.env.MAGCAL_JS ? pathToFileURL(`${process.env.MAGCAL_JS}/`).href : new URL('../../js/', import.meta.url).href;
const { createMagcal } = await import(new URL('src/index.node.js', js));
const m = await createMagcal();
const sim = m.simulate({ seed: 33 });
const enc = new TextEncoder();
const AZ8 = [0, 45, 90, 135, 180, 225, 270, 315];

/** Lines "t_ms,x,y" of set k, samples [from, to), time stamps in ms as a logger prints them. */
const tLines = (k, from, to, t0 = 100_000) => Array.from({ length: to - from }, (_, j) => {
  const i = from + j;
  return `${t0 + 10 * i},${sim.sets[k].x[i]},${sim.sets[k].y[i]}\n`;
}).join('');

/** Irregular chunks (1..61 bytes) as plain arrays for page.evaluate. */
function chunks(str, seed = 5) {
  const bytes = typeof str === 'string' ? enc.encode(str) : str;
  const out = [];
  let s = seed;
  for (let i = 0; i < bytes.length;) {
    s = (s * 1103515245 + 12345) % 2147483648;
    const n = 1 + (s % 61);
    out.push(Array.from(bytes.subarray(i, i + n)));
    i += n;
  }
  return out;
}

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
    assert.match(st.text, /^0° had a complete turn at 3\d\d samples and has gained \d+ samples since/);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});
