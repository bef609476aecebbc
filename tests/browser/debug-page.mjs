// Opens the page, prints console messages and page errors (a debugging aid).
import { chromium } from 'playwright-core';
import { fileURLToPath } from 'node:url';
import { startServer } from '../../examples/browser/serve.mjs';
const here = (p) => fileURLToPath(new URL(p, import.meta.url));
const server = await startServer({ root: process.env.MAGCAL_APP_ROOT ?? here('../..'), port: 0 });
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', args: ['--headless', '--no-sandbox', '--disable-gpu'] });
const page = await browser.newPage({ viewport: { width: Number(process.env.W ?? 1366), height: 900 } });
page.on('console', (m) => console.log(`console.${m.type()}: ${m.text()}`));
page.on('pageerror', (e) => console.log(`pageerror: ${e.message}`));
await page.goto(`${server.url}/examples/browser/`);
await page.waitForTimeout(Number(process.env.WAIT ?? 3000));
if (process.env.SHOT) await page.screenshot({ path: process.env.SHOT, fullPage: true });
console.log('ready:', await page.evaluate(() => document.body.dataset.ready));
await browser.close();
await server.close();
