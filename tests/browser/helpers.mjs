// Shared set-up of the browser tests: the static server, Debian's Chromium
// through playwright-core, a page with console errors collected, and the
// steps a person takes (import a file and confirm its preview).
// MAGCAL_APP_ROOT serves another tree (e.g. the previous page, to check
// that a test fails there); MAGCAL_OUT moves the screenshots.
import { mkdir, writeFile } from 'node:fs/promises';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { startServer } from '../../examples/browser/serve.mjs';
import { CHROMIUM_FLAGS } from '../../js/test/helpers/static-server.js';

export const here = (p) => fileURLToPath(new URL(p, import.meta.url));
export const OUT = process.env.MAGCAL_OUT ?? here('./out/');

/** One server and one browser for a test file. */
export async function launch() {
  await mkdir(OUT, { recursive: true });
  const server = await startServer({ root: process.env.MAGCAL_APP_ROOT ?? here('../..'), port: 0 });
  const browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', args: CHROMIUM_FLAGS });
  return {
    server, browser,
    /** A fresh profile (empty localStorage) with the mock serial port and the page loaded. */
    async open({ width = 1366, height = 900, query = '', scale = 1 } = {}) {
      const context = await browser.newContext({ viewport: { width, height }, deviceScaleFactor: scale, acceptDownloads: true });
      await context.addInitScript({ path: here('./mock-serial.js') });
      const page = await context.newPage();
      const errors = [];
      page.on('console', (msg) => msg.type() === 'error' && errors.push(`console: ${msg.text()}`));
      page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
      await page.goto(`${server.url}/examples/browser/${query}`);
      await page.waitForSelector('body[data-ready="true"]');
      return { context, page, errors };
    },
    async close() {
      await browser.close();
      await server.close();
    },
  };
}

/** The page's session summary. */
export const sessionInfo = (page) => page.evaluate(() => {
  const s = window.magcalApp.session;
  return { total: s.totalSamples, sum: s.checksum(), azimuths: [...s.azimuthsDeg], current: s.currentAzimuthDeg };
});

/** Copies of an azimuth's samples. */
export const samplesAt = (page, az) => page.evaluate((a) => {
  const s = window.magcalApp.session.samples(a);
  return { x: [...s.x], y: [...s.y] };
}, az);

/**
 * Imports a file as a person does: picks it, and confirms the preview when
 * the page shows one (the previous page imported without asking, so a test
 * also runs there and fails on what it checks, not on a missing dialog).
 * Resolves when the status line names the file.
 */
export async function importFile(page, name, text, { confirm = true, mode = 'append', before } = {}) {
  // A file on disk is read by the browser itself (a large buffer would be
  // built inside the page by the test driver, one long task of its own).
  if (text?.path) await page.setInputFiles('#import', text.path);
  else await page.setInputFiles('#import', { name, mimeType: 'text/csv', buffer: Buffer.isBuffer(text) ? text : Buffer.from(text) });
  const dialog = await page.waitForSelector('#import-dialog[open]', { timeout: 10_000 }).catch(() => null);
  if (dialog) {
    if (before) await before();
    if (!confirm) return;
    if (mode === 'replace') await page.check('#import-mode-replace');
    await page.click('#import-confirm');
  }
  await page.waitForFunction((n) => document.querySelector('#source-status').textContent.includes(n)
    && !document.querySelector('#import-run:not([hidden])'), name, { timeout: 60_000 });
  return page.textContent('#source-status');
}

/** Waits for the page to have rendered: its redraw, then the figures over two more animation frames. */
export const frames = (page) => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => requestAnimationFrame(r)))));

/**
 * Writes the never-frozen test's input to `path`: the simulator's 8 azimuths
 * of 100,000 samples each (seed 7) as 'azimuth_deg,x,y' (10.5 MB).
 * @returns {Promise<number>} its size in bytes
 */
export async function writeBigCsv(m, path) {
  const big = m.simulate({ seed: 7, samplesPerTurn: 100_000, turnsPerAzimuth: 1 });
  let text = 'azimuth_deg,x,y\n';
  for (const s of big.sets) {
    const rows = new Array(s.x.length);
    for (let i = 0; i < s.x.length; i++) rows[i] = `${s.azimuthDeg},${s.x[i]},${s.y[i]}`;
    text += `${rows.join('\n')}\n`;
  }
  await writeFile(path, text);
  return text.length;
}

/** Trace categories for main-thread tasks with their thread (CPU) time and the page's marks. */
export const TASK_CATEGORIES = ['devtools.timeline', 'toplevel', 'blink.user_timing'];

/**
 * The page's main thread in a Chromium trace (the CrRendererMain with the
 * most events): its events, its top-level tasks of at least `minMs`
 * ({ts, end (µs, trace clock), wallMs, cpuMs}) and the page's
 * performance.mark()s ({name, ts}).
 */
export function mainThread(trace, minMs = 50) {
  const events = trace.traceEvents ?? trace;
  const names = new Map();
  for (const e of events) if (e.ph === 'M' && e.name === 'thread_name') names.set(`${e.pid}:${e.tid}`, e.args.name);
  const byThread = new Map();
  for (const e of events) {
    const k = `${e.pid}:${e.tid}`;
    if (names.get(k) !== 'CrRendererMain') continue;
    if (!byThread.has(k)) byThread.set(k, []);
    byThread.get(k).push(e);
  }
  const [key, own] = [...byThread].sort((a, b) => b[1].length - a[1].length)[0];
  const x = own.filter((e) => e.ph === 'X');
  const runs = x.filter((e) => e.name === 'ThreadControllerImpl::RunTask' || e.name === 'RunTask').sort((a, b) => a.ts - b.ts);
  // Outermost tasks only (a nested run loop runs tasks inside a task).
  const outer = [];
  for (const t of runs) if (!outer.length || t.ts >= outer.at(-1).ts + outer.at(-1).dur) outer.push(t);
  const tasks = outer.filter((t) => t.dur / 1000 >= minMs).map((t) => ({ ts: t.ts, end: t.ts + t.dur, wallMs: t.dur / 1000, cpuMs: (t.tdur ?? t.dur) / 1000 }));
  const marks = own.filter((e) => e.cat?.includes('blink.user_timing')).map((e) => ({ name: e.name, ts: e.ts }));
  return { key, events: x, tasks, marks };
}

/** Irregular chunks (1..61 bytes) of a string or bytes, as plain arrays for page.evaluate. */
export function chunks(str, seed = 5) {
  const bytes = typeof str === 'string' ? new TextEncoder().encode(str) : str;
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

/** Reloads the page and restores the stored session, once the last save is done. */
export async function reloadAndRestore(page) {
  await page.waitForFunction(() => document.querySelector('#save-status').dataset.ok === 'true');
  await page.waitForTimeout(600);
  await page.reload();
  await page.waitForSelector('#restore', { state: 'visible' });
  await page.click('#restore-yes');
  await page.waitForFunction(() => document.body.dataset.restore === 'restored');
}
