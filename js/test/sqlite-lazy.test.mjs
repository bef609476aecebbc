// The Node CLI's SQLite (sql.js, an optional dependency) is loaded only by
// the CLI commands that name a database (js/src/cli/sqlite-db.js): importing
// 'magcal' and calibrating never load it, nor does a CLI command without --db.
import test from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { readdirSync, readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { needsDatabase } from '../src/cli/sqlite-db.js';

const index = new URL('../src/index.node.js', import.meta.url).href;
const probe = (/** @type {string} */ then) => `
import { createRequire } from 'node:module';
const require = createRequire(import.meta.url);
const { createMagcal } = await import(${JSON.stringify(index)});
const m = await createMagcal();
m.calibrateMany([]);
${then}
console.log(JSON.stringify(Object.keys(require.cache).filter((k) => /sql\\.js|sql-wasm/.test(k))));
`;
const run = (/** @type {string} */ code) => {
  const r = spawnSync(process.execPath, ['--input-type=module', '-e', code], { encoding: 'utf8', cwd: fileURLToPath(new URL('..', import.meta.url)) });
  assert.equal(r.status, 0, r.stderr);
  return JSON.parse(r.stdout.trim().split('\n').pop() ?? '[]');
};

test("importing 'magcal' does not load sql.js (and the probe would see it if it did)", () => {
  assert.deepEqual(run(probe('')), []);
  assert.ok(run(probe("await import('sql.js');")).length > 0, 'the probe sees sql.js once it is loaded');
});

test('only the source of the CLI database imports sql.js, and only the database commands load it', () => {
  const src = fileURLToPath(new URL('../src/', import.meta.url));
  const users = readdirSync(src, { recursive: true, encoding: 'utf8' })
    .filter((f) => f.endsWith('.js') && /['"]sql\.js['"]/.test(readFileSync(`${src}${f}`, 'utf8')));
  assert.deepEqual(users, ['cli/sqlite-db.js']);
  assert.equal(needsDatabase(['history', 'u1', '--db', 'x.sqlite']), true);
  assert.equal(needsDatabase(['batch', 'a.csv', '--db', 'x.sqlite']), true);
  assert.equal(needsDatabase(['batch', 'a.csv', '--db=x.sqlite']), true);
  assert.equal(needsDatabase(['batch', 'a.csv', '--summary', 's.csv']), false);
  assert.equal(needsDatabase(['calibrate', 'a.csv']), false);
});
