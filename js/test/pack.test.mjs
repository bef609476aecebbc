// The packed package, installed into an empty folder, imports and runs its CLI.
import test from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync, readFileSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

const pkgDir = fileURLToPath(new URL('..', import.meta.url));
const npm = (args, cwd) => execFileSync('npm', args, { cwd, encoding: 'utf8', env: { ...process.env, npm_config_update_notifier: 'false' } });

test('npm pack -> install in an empty folder -> import and npx magcal work', { timeout: 120_000 }, () => {
  const work = mkdtempSync(join(tmpdir(), 'magcal-pack-'));
  const packed = JSON.parse(npm(['pack', '--json', '--pack-destination', work], pkgDir));
  const files = packed[0].files.map((f) => f.path);
  for (const f of ['package.json', 'index.d.ts', 'src/index.node.js', 'src/index.web.js', 'bin/magcal.js', 'dist/magcal_wasm.wasm', 'dist/magcal_wasm.mjs'])
    assert.ok(files.includes(f), `${f} is in the package`);
  assert.ok(!files.some((f) => f.startsWith('test/') || f.startsWith('node_modules/')), 'no tests or deps packed');

  const app = join(work, 'app');
  execFileSync('mkdir', ['-p', app]);
  writeFileSync(join(app, 'package.json'), '{"name": "app", "private": true, "type": "module"}\n');
  npm(['install', '--no-audit', '--no-fund', '--offline', join(work, packed[0].filename)], app);

  writeFileSync(join(app, 'use.mjs'), `
    import { createMagcal, calibrationToJSON } from 'magcal';
    const m = await createMagcal();
    const cal = m.calibrate(m.simulate({ seed: 8 }).sets);
    console.log(JSON.parse(calibrationToJSON(cal)).schema);
  `);
  assert.equal(execFileSync(process.execPath, ['use.mjs'], { cwd: app, encoding: 'utf8' }).trim(), 'magcal.calibration');

  const csv = execFileSync('npx', ['--no', 'magcal', 'simulate', '--seed', '8'], { cwd: app, encoding: 'utf8' });
  writeFileSync(join(app, 'capture.csv'), csv);
  const r = spawnSync('npx', ['--no', 'magcal', 'calibrate', 'capture.csv', '--out', 'cal.json'], { cwd: app, encoding: 'utf8' });
  assert.equal(r.status, 0, r.stderr);
  assert.ok(existsSync(join(app, 'cal.json')));
  assert.equal(JSON.parse(readFileSync(join(app, 'cal.json'), 'utf8')).version, 1);
});
