// The browser entry in headless Chromium (Debian's /usr/bin/chromium driven by
// playwright-core), loaded from a plain static server on 127.0.0.1 with an
// import map and no bundler; results must match the native parity vectors.
import test from 'node:test';
import assert from 'node:assert/strict';
import { createServer } from 'node:http';
import { readFile } from 'node:fs/promises';
import { existsSync, readFileSync } from 'node:fs';
import { join, normalize } from 'node:path';
import { fileURLToPath } from 'node:url';
import { compareDocs } from './helpers/parity.js';

const CHROMIUM = process.env.MAGCAL_CHROMIUM || '/usr/bin/chromium';
const root = fileURLToPath(new URL('../../', import.meta.url));
const types = { '.js': 'text/javascript', '.mjs': 'text/javascript', '.wasm': 'application/wasm', '.json': 'application/json', '.csv': 'text/plain', '.html': 'text/html' };

const page = `<!doctype html><meta charset="utf-8">
<script type="importmap">{"imports": {"magcal": "/js/src/index.web.js", "magcal/worker": "/js/src/worker.web.js"}}</script>
<script type="module">
  import { createMagcal, groupByAzimuth, calibrationToJSON } from 'magcal';
  import { calibrateInWorker } from 'magcal/worker';
  try {
    const m = await createMagcal();
    const bytes = new Uint8Array(await (await fetch('/tests/data/eight.csv')).arrayBuffer());
    const p = m.createStreamParser();
    const batches = [];
    for (let at = 0; at < bytes.length; at += 777) batches.push(p.feed(bytes.subarray(at, at + 777)));
    batches.push(p.finish());
    const sets = groupByAzimuth(batches);
    const cal = m.calibrate(sets, undefined, p.counts);
    const viaWorker = await calibrateInWorker(sets);
    viaWorker.report.input = cal.report.input;  // the worker is given arrays, not text
    window.result = { json: calibrationToJSON(cal), worker: calibrationToJSON(viaWorker) };
  } catch (e) {
    window.result = { error: String(e && e.stack || e) };
  }
</script>`;

let chromium = null;
try {
  ({ chromium } = await import('playwright-core'));
} catch {
  /* not installed: skipped below */
}
const skip = !chromium ? 'playwright-core not installed' : !existsSync(CHROMIUM) ? `${CHROMIUM} not found` : false;

test('browser entry in headless Chromium matches the native vectors', { skip, timeout: 60_000 }, async () => {
  const server = createServer(async (req, res) => {
    const url = new URL(req.url ?? '/', 'http://x');
    if (url.pathname === '/smoke.html') return res.writeHead(200, { 'content-type': 'text/html' }).end(page);
    const file = normalize(join(root, decodeURIComponent(url.pathname)));
    if (!file.startsWith(root)) return res.writeHead(403).end();
    try {
      const body = await readFile(file);
      res.writeHead(200, { 'content-type': types[file.slice(file.lastIndexOf('.'))] ?? 'application/octet-stream' }).end(body);
    } catch {
      res.writeHead(404).end();
    }
  });
  await new Promise((r) => server.listen(0, '127.0.0.1', r));
  const port = /** @type {any} */ (server.address()).port;
  const browser = await chromium.launch({
    executablePath: CHROMIUM,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
      '--disable-sync', '--no-first-run', '--disable-quic'],
    // Playwright gives each launch a fresh temporary profile (--user-data-dir).
  });
  try {
    const tab = await browser.newPage();
    const errors = [];
    tab.on('pageerror', (e) => errors.push(String(e)));
    await tab.goto(`http://127.0.0.1:${port}/smoke.html`);
    await tab.waitForFunction(() => /** @type {any} */ (window).result, null, { timeout: 30_000 });
    const result = await tab.evaluate(() => /** @type {any} */ (window).result);
    assert.equal(result.error, undefined, result.error);
    assert.deepEqual(errors, []);
    const native = JSON.parse(readFileSync(join(root, 'tests/data/eight-default.native.json'), 'utf8'));
    // Same bound as test/parity.test.mjs; the browser's wasm equals Node's.
    const r = compareDocs(JSON.parse(result.json), native);
    assert.deepEqual(r.mismatches, []);
    assert.ok(r.worst <= 1e-11, `${r.worst} at ${r.where}`);
    assert.equal(result.worker, result.json);
  } finally {
    await browser.close();
    server.close();
  }
});
