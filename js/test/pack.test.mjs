// The packed package, installed into an empty folder, imports and runs its CLI.
import test from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync, readFileSync, existsSync, cpSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

const pkgDir = fileURLToPath(new URL('..', import.meta.url));
const npm = (args, cwd) => execFileSync('npm', args, { cwd, encoding: 'utf8', env: { ...process.env, npm_config_update_notifier: 'false' } });

test('npm pack -> install in an empty folder -> import and npx magcal work', { timeout: 120_000 }, () => {
  const work = mkdtempSync(join(tmpdir(), 'magcal-pack-'));
  const packed = JSON.parse(npm(['pack', '--json', '--pack-destination', work], pkgDir));
  const files = packed[0].files.map((f) => f.path);
  for (const f of ['package.json', 'LICENSE', 'CHANGELOG.md', 'index.d.ts', 'index.d.cts', 'worker.d.ts', 'capture.d.ts', 'device.d.ts', 'wasm.d.ts',
    'src/index.node.js', 'src/index.cjs', 'src/index.web.js', 'src/worker.web.js', 'src/worker/web-worker.js', 'src/capture/node.js', 'bin/magcal.js',
    'dist/magcal_wasm.wasm', 'dist/magcal_wasm.symbols', 'dist/magcal_wasm.mjs', 'dist/magcal_sim.mjs'])
    assert.ok(files.includes(f), `${f} is in the package`);
  assert.ok(!files.some((f) => f.startsWith('scripts/')), 'no build scripts packed');
  assert.ok(!files.some((f) => f.startsWith('test/') || f.startsWith('node_modules/')), 'no tests or deps packed');

  const app = join(work, 'app');
  execFileSync('mkdir', ['-p', app]);
  writeFileSync(join(app, 'package.json'), '{"name": "app", "private": true, "type": "module"}\n');
  npm(['install', '--no-audit', '--no-fund', '--offline', join(work, packed[0].filename)], app);

  const installed = join(app, 'node_modules', 'magcal');
  assert.equal(readFileSync(join(installed, 'LICENSE'), 'utf8'), readFileSync(join(pkgDir, '..', 'LICENSE'), 'utf8'), 'the tarball carries the repository LICENSE');
  assert.equal(readFileSync(join(installed, 'CHANGELOG.md'), 'utf8'), readFileSync(join(pkgDir, '..', 'CHANGELOG.md'), 'utf8'), 'the tarball carries the repository CHANGELOG');
  const readme = readFileSync(join(installed, 'README.md'), 'utf8');
  assert.deepEqual(readme.match(/\]\((?!https?:|#)[^)]*\)/g), null, 'every link of the README works outside the repository');
  const meta = JSON.parse(readFileSync(join(installed, 'package.json'), 'utf8'));
  assert.equal(meta.license, 'MIT');
  assert.equal(meta.repository.url, 'git+https://github.com/magcal/magcal.git');
  assert.deepEqual(meta.sideEffects, ['./src/worker/web-worker.js', './src/worker/node-worker.js'], 'only the worker scripts have side effects');

  writeFileSync(join(app, 'use.mjs'), `
    import { createMagcal, calibrationToJSON } from 'magcal';
    import { calibrateInWorker } from 'magcal/worker';
    import { createRequire } from 'node:module';
    import { readFileSync } from 'node:fs';
    const wasmPath = createRequire(import.meta.url).resolve('magcal/wasm');
    const m = await createMagcal({ simulator: 'atStart' });
    const sets = m.simulate({ seed: 8 }).sets;
    const cal = m.calibrate(sets);
    const viaUrl = (await createMagcal({ wasmUrl: wasmPath })).calibrate(sets);
    const viaBytes = (await createMagcal({ wasmBinary: readFileSync(wasmPath) })).calibrate(sets);
    const viaWorker = await calibrateInWorker(sets);
    // The simulator's module from the installed package, loaded on demand (the default).
    const lazy = await createMagcal({ wasmBinary: readFileSync(wasmPath) });
    let before = '';
    try { lazy.simulate({ seed: 8 }); } catch (e) { before = e.code; }
    await lazy.loadSimulator();
    const same = lazy.simulate({ seed: 8 }).sets[3].x[7] === sets[3].x[7];
    console.log(JSON.parse(calibrationToJSON(cal)).schema, wasmPath.endsWith('magcal/dist/magcal_wasm.wasm'),
      [viaUrl, viaBytes, viaWorker].every((c) => c.b[0] === cal.b[0] && c.K[1][0] === cal.K[1][0]), before, same);
  `);
  assert.equal(execFileSync(process.execPath, ['use.mjs'], { cwd: app, encoding: 'utf8' }).trim(), 'magcal.calibration true true INVALID_ARGUMENT true');

  // TypeScript consumers of the installed package: an ES module importing
  // every typed subpath, and a CommonJS one (module nodenext, .cts) with a
  // static import (types from index.d.cts) and the import() recipe.
  writeFileSync(join(app, 'every.mts'), `
    import { createMagcal, MagcalError, type ErrorCode } from 'magcal';
    import { calibrateInWorker, createCalibrationWorker } from 'magcal/worker';
    import 'magcal/worker/script';
    import { CaptureSession } from 'magcal/capture';
    import { captureFromStream, replayCsvFile } from 'magcal/capture/node';
    import * as device from 'magcal/device';
    import wasmUrl from 'magcal/wasm';
    const url: string = wasmUrl;
    const m = await createMagcal({ wasmUrl: url, simulator: 'onDemand', simulatorUrl: new URL('file:///x.mjs') });
    try { await m.loadSimulator(); } catch (e) { if (e instanceof MagcalError) { const c: ErrorCode = e.code; void [c, e.details?.url]; } }
    void [calibrateInWorker, createCalibrationWorker, CaptureSession, captureFromStream, replayCsvFile, device];
  `);
  writeFileSync(join(app, 'cjs.cts'), `
    import { createMagcal, calibrationToJSON } from 'magcal';
    async function main(): Promise<string> {
      const viaImport = await import('magcal');
      const m = await createMagcal({ simulator: 'atStart' });
      const cal = m.calibrate(m.simulate({ seed: 8 }).sets);
      return calibrationToJSON(cal) === viaImport.calibrationToJSON(cal) ? 'cjs ok' : 'cjs differs';
    }
    main().then((r) => console.log(r), (e) => { console.error(e); throw e; });
  `);
  writeFileSync(join(app, 'tsconfig.json'), JSON.stringify({ compilerOptions: { strict: true, module: 'nodenext', moduleResolution: 'nodenext', target: 'es2022',
    lib: ['es2022', 'esnext.disposable', 'dom'], types: [], outDir: 'out', skipLibCheck: false }, files: ['every.mts', 'cjs.cts'] }));
  const tsc = join(pkgDir, 'node_modules', 'typescript', 'bin', 'tsc');
  const typed = spawnSync(process.execPath, [tsc, '-p', '.'], { cwd: app, encoding: 'utf8' });
  assert.equal(typed.status, 0, `tsc over every subpath and the CommonJS recipe: ${typed.stdout}${typed.stderr}`);
  // The CommonJS output runs: require('magcal') on this Node, import() in any.
  assert.match(readFileSync(join(app, 'out', 'cjs.cjs'), 'utf8'), /require\("magcal"\)/);
  assert.equal(execFileSync(process.execPath, ['out/cjs.cjs'], { cwd: app, encoding: 'utf8' }).trim(), 'cjs ok');

  const csv = execFileSync('npx', ['--no', 'magcal', 'simulate', '--seed', '8'], { cwd: app, encoding: 'utf8' });
  writeFileSync(join(app, 'capture.csv'), csv);
  const r = spawnSync('npx', ['--no', 'magcal', 'calibrate', 'capture.csv', '--out', 'cal.json'], { cwd: app, encoding: 'utf8' });
  assert.equal(r.status, 0, r.stderr);
  assert.ok(existsSync(join(app, 'cal.json')));
  assert.equal(JSON.parse(readFileSync(join(app, 'cal.json'), 'utf8')).version, 1);
});

test('npm pack of a checkout without the wasm build fails with a clear message', { timeout: 60_000 }, () => {
  // A copy of the package as a clean checkout has it: sources, no dist/.
  const clean = mkdtempSync(join(tmpdir(), 'magcal-clean-'));
  for (const f of ['package.json', 'LICENSE', 'README.md', 'index.d.ts', 'index.d.cts', 'worker.d.ts', 'capture.d.ts', 'device.d.ts', 'wasm.d.ts', 'src', 'bin', 'scripts'])
    cpSync(join(pkgDir, f), join(clean, f), { recursive: true });
  cpSync(join(pkgDir, '..', 'CHANGELOG.md'), join(clean, 'CHANGELOG.md'));
  assert.ok(!existsSync(join(clean, 'dist')));
  const r = spawnSync('npm', ['pack', '--dry-run', '--json'], { cwd: clean, encoding: 'utf8', env: { ...process.env, npm_config_update_notifier: 'false' } });
  assert.notEqual(r.status, 0, 'packing without the wasm must fail');
  assert.match(r.stderr, /magcal prepack: refusing to pack/);
  assert.match(r.stderr, /dist\/magcal_wasm\.wasm is missing/);
  assert.match(r.stderr, /dist\/magcal_wasm\.mjs is missing/);
  assert.match(r.stderr, /dist\/magcal_sim\.mjs is missing/);
  assert.match(r.stderr, /scripts\/build-wasm\.sh/);

  // With the build in place the same copy packs (the guard is what failed).
  cpSync(join(pkgDir, 'dist'), join(clean, 'dist'), { recursive: true });
  const ok = spawnSync('npm', ['pack', '--dry-run', '--json'], { cwd: clean, encoding: 'utf8', env: { ...process.env, npm_config_update_notifier: 'false' } });
  assert.equal(ok.status, 0, ok.stderr);
  assert.ok(JSON.parse(ok.stdout)[0].files.some((f) => f.path === 'LICENSE'));
});
