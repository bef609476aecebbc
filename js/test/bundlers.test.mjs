// The packed tarball in real bundler apps (examples/bundlers/: Vite, build
// and dev server; webpack 5, production and development; esbuild; Rollup):
// each app is copied to a temporary folder, gets its pinned devDependencies
// (npm ci) and the tarball, is built (or served by its dev server), served
// as static files and run in headless Chromium, where it loads the wasm and
// calibrates on the page and in the calibration worker. The webpack, Rollup
// and Vite dev apps have no magcal-specific configuration.
import test from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawn } from 'node:child_process';
import { cpSync, existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { createServer } from 'node:net';
import { fileURLToPath } from 'node:url';
import { createMagcal, calibrationToJSON } from '../src/index.node.js';
import { serveStatic, CHROMIUM_FLAGS } from './helpers/static-server.js';

const CHROMIUM = process.env.MAGCAL_CHROMIUM || '/usr/bin/chromium';
const pkgDir = fileURLToPath(new URL('..', import.meta.url));
const apps = fileURLToPath(new URL('../../examples/bundlers/', import.meta.url));
const env = { ...process.env, npm_config_update_notifier: 'false', npm_config_fund: 'false', npm_config_audit: 'false' };
const run = (cmd, args, cwd) => execFileSync(cmd, args, { cwd, env, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });

let chromium = null;
try {
  ({ chromium } = await import('playwright-core'));
} catch {
  /* not installed: skipped below */
}
const skip = process.env.MAGCAL_SKIP_BUNDLERS ? 'MAGCAL_SKIP_BUNDLERS is set'
  : !chromium ? 'playwright-core not installed' : !existsSync(CHROMIUM) ? `${CHROMIUM} not found` : false;

const work = skip ? '' : mkdtempSync(join(tmpdir(), 'magcal-bundlers-'));
/** The tarball, packed once for both apps. */
const tarball = skip ? '' : join(work, JSON.parse(run('npm', ['pack', '--json', '--pack-destination', work], pkgDir))[0].filename);

/** Opens the page, waits for window.result, returns it with the page's errors and wasm responses. */
async function runPage(url) {
  const browser = await chromium.launch({
    executablePath: CHROMIUM,
    args: CHROMIUM_FLAGS,
  });
  try {
    const page = await browser.newPage();
    const errors = [];
    const wasm = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    // The browser's own favicon request is not the app's.
    page.on('console', (m) => { if (m.type() === 'error' && !/Failed to load resource/.test(m.text())) errors.push(m.text()); });
    page.on('response', (r) => {
      if (r.url().endsWith('.wasm')) wasm.push({ url: r.url(), status: r.status(), type: r.headers()['content-type'] });
      if (r.status() >= 400 && !r.url().endsWith('/favicon.ico')) errors.push(`HTTP ${r.status()} ${r.url()}`);
    });
    await page.goto(url);
    await page.waitForFunction(() => /** @type {any} */ (window).result !== undefined, null, { timeout: 30_000 });
    const result = await page.evaluate(() => /** @type {any} */ (window).result);
    return { result, errors, wasm };
  } finally {
    await browser.close();
  }
}

/** Copies an app, installs its lockfile's devDependencies and the tarball, builds it. */
function prepare(name, buildArgs) {
  const dir = join(work, name);
  cpSync(join(apps, name), dir, { recursive: true, filter: (src) => !/node_modules|[/\\]dist$/.test(src) });
  run('npm', ['ci', '--no-audit', '--no-fund'], dir);
  run('npm', ['install', '--no-save', '--no-audit', '--no-fund', tarball], dir);
  const installed = JSON.parse(readFileSync(join(dir, 'node_modules', 'magcal', 'package.json'), 'utf8'));
  assert.equal(installed.version, JSON.parse(readFileSync(join(pkgDir, 'package.json'), 'utf8')).version);
  assert.ok(!existsSync(join(dir, 'node_modules', 'magcal', 'test')), 'installed from the tarball, not linked to the source tree');
  const log = run(buildArgs[0], buildArgs.slice(1), dir);
  return { dir, log };
}

// What Node computes for the pages' input (simulate({seed: 11})): the same wasm, so the same digits.
const node = skip ? null : await createMagcal({ simulator: 'atStart' });
const expected = node ? calibrationToJSON(node.calibrate(node.simulate({ seed: 11 }).sets)) : '';

/** The calibration on the page is Node's, digit for digit, and near the simulator's truth. */
function checkResult({ result, errors, wasm }) {
  assert.equal(result.error, undefined, result.error);
  assert.deepEqual(errors, []);
  assert.equal(result.json, expected, 'the page calibrates exactly as Node does');
  assert.ok(Math.hypot(result.b[0] - result.truthB[0], result.b[1] - result.truthB[1]) < 5, `b ${result.b} vs truth ${result.truthB}`);
  assert.equal(result.worker, true, 'the worker calibrates identically');
  assert.ok(wasm.length >= 1 && wasm.every((w) => w.status === 200 && w.type === 'application/wasm'), JSON.stringify(wasm));
}

test('Vite 6 app: vite build of the packed tarball loads and calibrates in Chromium', { skip, timeout: 300_000 }, async () => {
  const { dir, log } = prepare('vite', ['npx', '--no', 'vite', 'build']);
  assert.match(log, /built in/);
  const server = await serveStatic(join(dir, 'dist'));
  try {
    const r = await runPage(server.url);
    checkResult(r);
    assert.equal(r.result.fallback, true, 'the default wasm lookup also works in the Vite build');
    assert.match(r.result.wasmUrl, /\/assets\/magcal_wasm-[\w-]+\.wasm$/);
    console.log(`# vite: b = ${r.result.b.map((v) => v.toFixed(2))}, wasm ${r.wasm.map((w) => new URL(w.url).pathname)}`);
  } finally {
    await server.close();
  }
});

test('esbuild app: the packed tarball bundled by esbuild loads and calibrates in Chromium', { skip, timeout: 300_000 }, async () => {
  const { dir } = prepare('esbuild', ['node', 'build.mjs']);
  const server = await serveStatic(join(dir, 'dist'));
  try {
    const r = await runPage(server.url);
    checkResult(r);
    assert.match(r.result.wasmUrl, /^\/magcal_wasm-\w+\.wasm$/);
    console.log(`# esbuild: b = ${r.result.b.map((v) => v.toFixed(2))}, wasm ${r.wasm.map((w) => new URL(w.url).pathname)}`);
  } finally {
    await server.close();
  }
});

for (const mode of ['production', 'development']) {
  test(`webpack 5 app, mode ${mode}, no magcal config: loads and calibrates in Chromium`, { skip, timeout: 300_000 }, async () => {
    const { dir } = prepare('webpack', ['npm', 'run', mode === 'production' ? 'build' : 'build:dev']);
    const server = await serveStatic(join(dir, 'dist'));
    try {
      cpSync(join(dir, 'index.html'), join(dir, 'dist', 'index.html'));
      const r = await runPage(server.url);
      checkResult(r);
      assert.equal(r.result.simulatorBefore, false, 'createMagcal() left the simulator for loadSimulator()');
      console.log(`# webpack ${mode}: b = ${r.result.b.map((v) => v.toFixed(2))}, wasm ${r.wasm.map((w) => new URL(w.url).pathname)}`);
    } finally {
      await server.close();
    }
  });
}

test('Rollup 4 app (node-resolve, import-meta-assets): loads and calibrates in Chromium', { skip, timeout: 300_000 }, async () => {
  const { dir } = prepare('rollup', ['npm', 'run', 'build']);
  cpSync(join(dir, 'index.html'), join(dir, 'dist', 'index.html'));
  const server = await serveStatic(join(dir, 'dist'));
  try {
    const r = await runPage(server.url);
    checkResult(r);
    assert.equal(r.result.simulatorBefore, false);
    assert.match(r.result.wasmUrl, /^\/assets\/magcal_wasm-[\w-]+\.wasm$/, 'the glue\'s own lookup, emitted by the plugin');
    console.log(`# rollup: b = ${r.result.b.map((v) => v.toFixed(2))}, wasm ${r.wasm.map((w) => new URL(w.url).pathname)}`);
  } finally {
    await server.close();
  }
});

/** Starts `vite` (its dev server) in dir on a free port; resolves to {url, stop}. */
async function viteDev(dir, args = []) {
  // A port free now (Vite's own default, 5173, may be another server's).
  const port = await new Promise((r) => { const srv = createServer().listen(0, '127.0.0.1', () => { const a = srv.address(); srv.close(() => r(a.port)); }); });
  return new Promise((resolve, reject) => {
    // Vite's own script, not npx (which would take the flags for npm's).
    const p = spawn(process.execPath, [join(dir, 'node_modules', 'vite', 'bin', 'vite.js'), '--host', '127.0.0.1', '--port', String(port), '--strictPort', ...args], { cwd: dir, env: { ...env, NO_COLOR: '1', FORCE_COLOR: '0' }, stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '';
    const timer = setTimeout(() => { p.kill('SIGKILL'); reject(new Error(`vite did not start: ${out}`)); }, 60_000);
    const look = (d) => {
      out += d;
      const hit = /Local:\s+(http:\/\/127\.0\.0\.1:\d+\/)/.exec(out);
      if (hit) {
        clearTimeout(timer);
        resolve({ url: hit[1], out: () => out, stop: () => new Promise((r) => { if (p.exitCode !== null || p.signalCode !== null) return r(undefined); p.once('exit', r); p.kill('SIGTERM'); }) });
      }
    };
    p.stdout.on('data', look);
    p.stderr.on('data', look);
    p.on('exit', (code) => { clearTimeout(timer); reject(new Error(`vite exited (${code}): ${out}`)); });
  });
}

test('Vite 6 dev server: the app calibrates, and without optimizeDeps.exclude the error names the fix', { skip, timeout: 300_000 }, async () => {
  const { dir } = prepare('vite', ['node', '-e', '']);
  const dev = await viteDev(dir);
  try {
    const r = await runPage(dev.url);
    checkResult(r);
    assert.equal(r.result.fallback, true, 'the default lookup works in the dev server too');
  } finally {
    await dev.stop();
  }
  // The same app with a config that pre-bundles magcal (Vite's default):
  // the explicit wasmUrl still works, the worker script and the default
  // lookup do not, and the error says where and what to change.
  writeFileSync(join(dir, 'prebundled.config.js'), "export default { build: { target: 'es2022' }, optimizeDeps: { esbuildOptions: { target: 'es2022' } } };\n");
  const pre = await viteDev(dir, ['--config', 'prebundled.config.js', '--force']);
  try {
    const { result } = await runPage(pre.url);
    assert.match(result.error, /LOAD_FAILED|cannot load the calibration worker script from http:\/\/127\.0\.0\.1:\d+\/node_modules\/\.vite\/deps\//, result.error);
    assert.match(result.error, /optimizeDeps: \{ exclude: \['magcal'\] \}/);
    assert.match(result.error, /workerUrl/);
  } finally {
    await pre.stop();
  }
});
