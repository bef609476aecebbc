// The page's type check: tsc over js/app/tsconfig.json (allowJs, checkJs,
// strict, noEmit) with the JSDoc types of js/app. The files it lists are
// those that check clean today; the rest of js/app is named below, so a new
// file must join one list or the other, and each one moved over makes the
// check wider (docs/browser-app.md, "Type check").
import test from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { readFileSync, readdirSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

const app = fileURLToPath(new URL('../app/', import.meta.url));
const tsc = fileURLToPath(new URL('../node_modules/typescript/bin/tsc', import.meta.url));
const config = JSON.parse(readFileSync(`${app}tsconfig.json`, 'utf8'));

/** Not yet checked: their JSDoc types are still to be written (strict: implicit any, possibly-null elements). */
const NOT_YET = ['app.js', 'batch-summary.js', 'calibrate.js', 'calibration-worker.js', 'capture-control.js', 'certificate.js', 'device-lazy.js', 'device-send.js',
  'figure-controls.js', 'import-flow.js', 'import-worker.js', 'importer.js', 'live-check.js', 'live-correction.js', 'parse-file.js', 'plots.js',
  'readout.js', 'render.js', 'report.js', 'restore.js', 'saving.js', 'session-files.js', 'session-worker.js', 'sessions.js', 'shortcuts.js',
  'sources.js', 'status.js', 'sw.js'];

test('js/app type-checks under strict with checkJs (tsc -p js/app)', () => {
  const o = config.compilerOptions;
  assert.deepEqual([o.allowJs, o.checkJs, o.strict, o.noEmit], [true, true, true, true], 'the check stays strict');
  const r = spawnSync(process.execPath, [tsc, '-p', app], { encoding: 'utf8' });
  assert.equal(r.status, 0, `tsc -p js/app:\n${r.stdout}${r.stderr}`);
  assert.equal(r.stdout.trim(), '');
});

test('every js/app script is either type-checked or named as not yet', () => {
  const scripts = readdirSync(app).filter((f) => f.endsWith('.js')).sort();
  const checked = [...config.files].sort();
  assert.deepEqual(checked.filter((f) => NOT_YET.includes(f)), [], 'a file is in one list only');
  assert.deepEqual([...checked, ...NOT_YET].sort(), scripts, 'a new file joins one of the lists');
  console.log(`# type-checked: ${checked.length} of ${scripts.length} files (${checked.join(', ')})`);
});
