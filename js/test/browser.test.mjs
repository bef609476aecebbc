// The browser entry in headless Chromium (Debian's /usr/bin/chromium driven by
// playwright-core), loaded from a plain static server on 127.0.0.1 with an
// import map and no bundler; results must match the native parity vectors.
import test from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { compareDocs } from './helpers/parity.js';
import { serveStatic, CHROMIUM_FLAGS } from './helpers/static-server.js';

const CHROMIUM = process.env.MAGCAL_CHROMIUM || '/usr/bin/chromium';
const root = fileURLToPath(new URL('../../', import.meta.url));

const page = `<!doctype html><meta charset="utf-8">
<script type="importmap">{"imports": {"magcal": "/js/src/index.web.js", "magcal/worker": "/js/src/worker.web.js"}}</script>
<script type="module">
  import { createMagcal, calibrationToJSON } from 'magcal';
  import { calibrateInWorker } from 'magcal/worker';
  try {
    const m = await createMagcal();
    const bytes = new Uint8Array(await (await fetch('/tests/data/eight.csv')).arrayBuffer());
    const p = m.createStreamParser();
    const batches = [];
    for (let at = 0; at < bytes.length; at += 777) batches.push(p.feed(bytes.subarray(at, at + 777)));
    batches.push(p.finish());
    const sets = m.groupByAzimuth(batches);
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
  const server = await serveStatic(root, { pages: { '/smoke.html': page } });
  const browser = await chromium.launch({
    executablePath: CHROMIUM,
    args: CHROMIUM_FLAGS,
    // Playwright gives each launch a fresh temporary profile (--user-data-dir).
  });
  try {
    const tab = await browser.newPage();
    const errors = [];
    tab.on('pageerror', (e) => errors.push(String(e)));
    await tab.goto(`${server.url}smoke.html`);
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
    await server.close();
  }
});
