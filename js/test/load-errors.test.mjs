// What the package says when a file it loads is missing: the main module's
// wasm, the simulator's module, a worker script. Each error is LOAD_FAILED
// and names the URL tried, what happened there and the option that sets it.
// In Node (paths) and in headless Chromium (HTTP: a 404, an HTML fallback
// page, a missing worker script), where the page also checks that
// createMagcal() does not request the simulator's module until asked.
// Its own file: the Node part relies on a process whose shared instance has
// not loaded the simulator yet.
import test from 'node:test';
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { createMagcal, MagcalError } from '../src/index.node.js';
import { calibrateInWorker } from '../src/worker.node.js';
import { serveStatic, CHROMIUM_FLAGS } from './helpers/static-server.js';

const root = fileURLToPath(new URL('../../', import.meta.url));
const CHROMIUM = process.env.MAGCAL_CHROMIUM || '/usr/bin/chromium';

/** @param {RegExp} url @param {string} option @param {RegExp} reason */
const loadFailed = (url, option, reason) => (e) => {
  assert.ok(e instanceof MagcalError, String(e));
  assert.equal(e.code, 'LOAD_FAILED');
  assert.match(e.message, url);
  assert.ok(e.message.includes(option), `${e.message} names ${option}`);
  assert.match(e.message, reason);
  assert.match(e.details.url, url);
  return true;
};

test('Node: createMagcal() leaves the simulator unloaded; simulate() says how to load it', async () => {
  const m = await createMagcal();
  assert.equal(m.simulatorLoaded, false);
  assert.throws(() => m.simulate({ seed: 1 }), (e) => e.code === 'INVALID_ARGUMENT' && /loadSimulator\(\).*simulator: 'atStart'/.test(e.message));
  const eager = await createMagcal({ simulator: 'atStart' });
  assert.equal(eager, m, 'the same instance, now with the simulator');
  assert.equal(m.simulatorLoaded, true);
  assert.equal(m.simulate({ seed: 1, azimuthsDeg: [0], samplesPerTurn: 40 }).sets[0].x.length, 40);
});

test('Node: a wrong wasmUrl, simulatorUrl or workerUrl names the path and the option', async () => {
  await assert.rejects(createMagcal({ wasmUrl: '/nowhere/magcal_wasm.wasm' }),
    loadFailed(/\/nowhere\/magcal_wasm\.wasm/, 'createMagcal({ wasmUrl })', /no such file/));
  await assert.rejects(createMagcal({ wasmUrl: fileURLToPath(new URL('../package.json', import.meta.url)) }),
    loadFailed(/package\.json/, 'createMagcal({ wasmUrl })', /bytes that are not wasm \(they start "\{/));
  const m = await createMagcal({ wasmUrl: fileURLToPath(new URL('../dist/magcal_wasm.wasm', import.meta.url)), simulatorUrl: '/nowhere/magcal_sim.mjs' });
  await assert.rejects(m.loadSimulator(), loadFailed(/\/nowhere\/magcal_sim\.mjs/, 'createMagcal({ simulatorUrl })', /no such file/));
  assert.equal(m.simulatorLoaded, false);
  await assert.rejects(calibrateInWorker([], undefined, { workerUrl: new URL('file:///nowhere/worker.js') }),
    loadFailed(/\/nowhere\/worker\.js/, 'createCalibrationWorker({ workerUrl })', /Cannot find module/));
  await assert.rejects(calibrateInWorker([], undefined, { wasmUrl: '/nowhere/w.wasm' }),
    loadFailed(/\/nowhere\/w\.wasm/, 'worker option wasmUrl', /no such file/));
});

let chromium = null;
try {
  ({ chromium } = await import('playwright-core'));
} catch {
  /* not installed: skipped below */
}
const skip = !chromium ? 'playwright-core not installed' : !existsSync(CHROMIUM) ? `${CHROMIUM} not found` : false;

const page = `<!doctype html><meta charset="utf-8">
<script type="importmap">{"imports": {"magcal": "/js/src/index.web.js", "magcal/worker": "/js/src/worker.web.js"}}</script>
<script type="module">
  import { createMagcal } from 'magcal';
  import { calibrateInWorker } from 'magcal/worker';
  const caught = async (f) => { try { await f(); return { none: true }; } catch (e) { return { code: e.code, message: e.message, details: e.details }; } };
  const sims = () => performance.getEntriesByType('resource').filter((r) => /magcal_sim/.test(r.name)).map((r) => new URL(r.name).pathname);
  const m = await createMagcal();
  const simBefore = sims();
  const ok = m.calibrate(await (await import('/js/test/load-errors.sets.js')).sets(m)).b;
  window.result = {
    simBefore, ok,
    wasm404: await caught(() => createMagcal({ wasmUrl: '/missing/magcal_wasm.wasm' })),
    wasmHtml: await caught(() => createMagcal({ wasmUrl: '/fallback/magcal_wasm.wasm' })),
    sim404: await caught(async () => (await createMagcal({ wasmUrl: '/js/dist/magcal_wasm.wasm', simulatorUrl: '/missing/magcal_sim.mjs' })).loadSimulator()),
    worker404: await caught(() => calibrateInWorker([], undefined, { workerUrl: '/missing/worker.js' })),
    workerWasm404: await caught(() => calibrateInWorker([], undefined, { wasmUrl: '/missing/w.wasm' })),
    simAfterErrors: sims(),
  };
  await m.loadSimulator();
  window.result.simLoaded = sims().includes('/js/dist/magcal_sim.mjs') && m.simulate({ seed: 3, azimuthsDeg: [0], samplesPerTurn: 30 }).sets[0].x.length === 30;
</script>`;
// A calibration input without the simulator: eight noisy circles.
const setsModule = `export function sets() {
  return [0, 45, 90, 135, 180, 225, 270, 315].map((azimuthDeg, k) => {
    const n = 90, x = new Float64Array(n), y = new Float64Array(n);
    for (let i = 0; i < n; i++) { const a = (2 * Math.PI * i) / n; x[i] = 120 + 300 * Math.cos(a) + ((i * 7 + k) % 5); y[i] = -40 + 260 * Math.sin(a) + ((i * 3 + k) % 4); }
    return { azimuthDeg, x, y };
  });
}`;

test('Chromium: missing wasm, HTML fallback, missing simulator and worker name URL, status and option', { skip, timeout: 60_000 }, async () => {
  // /fallback/ answers every path with an HTML page, as a dev server's SPA fallback does.
  const server = await serveStatic(root, { pages: { '/errors.html': page, '/fallback/magcal_wasm.wasm': '<!doctype html><title>app</title>' } });
  const browser = await chromium.launch({ executablePath: CHROMIUM, args: CHROMIUM_FLAGS });
  try {
    const tab = await browser.newPage();
    await tab.route('**/js/test/load-errors.sets.js', (r) => r.fulfill({ contentType: 'text/javascript', body: setsModule }));
    const errors = [];
    tab.on('pageerror', (e) => errors.push(String(e)));
    await tab.goto(`${server.url}errors.html`);
    await tab.waitForFunction(() => /** @type {any} */ (window).result?.simLoaded !== undefined, null, { timeout: 30_000 });
    const r = await tab.evaluate(() => /** @type {any} */ (window).result);
    assert.deepEqual(errors, []);
    assert.deepEqual(r.simBefore, [], 'createMagcal() did not request the simulator');
    assert.equal(r.ok.length, 2);
    const check = (e, url, option, reason) => {
      assert.equal(e.code, 'LOAD_FAILED', JSON.stringify(e));
      assert.ok(e.message.includes(url), `${e.message}: names ${url}`);
      assert.ok(e.message.includes(option), `${e.message}: names ${option}`);
      assert.match(e.message, reason);
      assert.ok(e.details.url.includes(url));
    };
    check(r.wasm404, `${server.url}missing/magcal_wasm.wasm`, 'createMagcal({ wasmUrl })', /HTTP 404/);
    check(r.wasmHtml, `${server.url}fallback/magcal_wasm.wasm`, 'createMagcal({ wasmUrl })', /HTML page \(text\/html, starts "<!do"\).*optimizeDeps/);
    check(r.sim404, `${server.url}missing/magcal_sim.mjs`, 'createMagcal({ simulatorUrl })', /HTTP 404/);
    check(r.worker404, `${server.url}missing/worker.js`, 'createCalibrationWorker({ workerUrl })', /HTTP 404/);
    check(r.workerWasm404, `${server.url}missing/w.wasm`, 'worker option wasmUrl', /HTTP 404/);
    assert.ok(r.simAfterErrors.length >= 1 && r.simAfterErrors.every((p) => p === '/missing/magcal_sim.mjs'), `only the failed simulatorUrl was requested: ${r.simAfterErrors}`);
    assert.equal(r.simLoaded, true);
  } finally {
    await browser.close();
    await server.close();
  }
});
