// Shared set-up of the browser tests: the static server, Debian's Chromium
// through playwright-core, a page with console errors collected, and the
// steps a person takes (import a file and confirm its preview).
// MAGCAL_APP_ROOT serves another tree (e.g. the previous page, to check
// that a test fails there); MAGCAL_OUT moves the screenshots.
import { mkdir } from 'node:fs/promises';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { startServer } from '../../examples/browser/serve.mjs';

export const here = (p) => fileURLToPath(new URL(p, import.meta.url));
export const OUT = process.env.MAGCAL_OUT ?? here('./out/');
const FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
  '--disable-sync', '--no-first-run', '--disable-quic'];

/** One server and one browser for a test file. */
export async function launch() {
  await mkdir(OUT, { recursive: true });
  const server = await startServer({ root: process.env.MAGCAL_APP_ROOT ?? here('../..'), port: 0 });
  const browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', args: FLAGS });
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

/** Waits for the page to have rendered (two animation frames). */
export const frames = (page) => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
