// One CLI by construction: the Node CLI runs the C++ CLI compiled to wasm
// (js/src/cli/wasm-cli.js) for every command the native one has, so both must
// print the same bytes on stdout and stderr and end with the same status, for
// good input and bad, text and JSON, usage errors, --help and --version. The
// native binary comes from MAGCAL_NATIVE_CLI (scripts/test-js.sh finds
// build/bin/magcal).
import test from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { copyFileSync, mkdirSync, mkdtempSync, readFileSync, readdirSync, writeFileSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

const bin = fileURLToPath(new URL('../bin/magcal.js', import.meta.url));
const native = process.env.MAGCAL_NATIVE_CLI;
const skip = !native && 'MAGCAL_NATIVE_CLI not set';
const dir = mkdtempSync(join(tmpdir(), 'magcal-parity-'));
const example = (f) => fileURLToPath(new URL(`../../examples/data/${f}`, import.meta.url));
const opts = (input) => ({ cwd: dir, input, maxBuffer: 64 << 20 });
const js = (args, input) => spawnSync(process.execPath, [bin, ...args], opts(input));
const nat = (args, input) => spawnSync(/** @type {string} */ (native), args, opts(input));

// The numbers a command prints may differ in their last digits, and only
// there: the native CLI's sin, cos, atan2, exp and log are glibc's, the wasm
// build's musl's (every other operation is the same IEEE arithmetic:
// docs/toolchain.md). Everything else, and all of stderr, is compared byte
// for byte.
const NUMBER = /[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?/g;
/** The printed step of a number with a fraction or exponent: 1e-6 for "1.234567", 0.1 for "1.2345e+03"; 0 for an integer (a count). */
function printedStep(/** @type {string} */ t) {
  const m = /(?:\.(\d*))?(?:[eE]([+-]?\d+))?$/.exec(t);
  if (!m || (m[1] === undefined && m[2] === undefined)) return 0;
  return 10 ** (-(m[1]?.length ?? 0) + Number(m[2] ?? 0));
}
/** Equal but for numbers that agree to 1e-12 (relative, or absolute near 0) or within one printed step. */
function sameButDigits(/** @type {string} */ a, /** @type {string} */ b) {
  if (a === b) return true;
  if (a.split(NUMBER).join('\0') !== b.split(NUMBER).join('\0')) return false;
  const na = a.match(NUMBER) ?? [], nb = b.match(NUMBER) ?? [];
  return na.length === nb.length && na.every((t, i) => {
    // The same text is equal even where it is no finite number (a hash's "7e930").
    if (t === nb[i]) return true;
    const x = Number(t), y = Number(nb[i]);
    return Math.abs(x - y) <= 1e-12 * Math.max(Math.abs(x), Math.abs(y), 1) ||
      Math.abs(x - y) <= 1.000001 * Math.max(printedStep(t), printedStep(nb[i]));
  });
}

/**
 * Runs `args` in both CLIs: the same exit status, stderr byte for byte,
 * stdout byte for byte but for the last digits of numbers; the files named in
 * `outputs` as stdout.
 */
function same(args, { input, outputs = [] } = {}) {
  const what = `magcal ${args.join(' ')}`;
  const n = nat(args, input);
  const nOut = outputs.map((f) => (existsSync(join(dir, f)) ? readFileSync(join(dir, f), 'utf8') : null));
  const j = js(args, input);
  const jOut = outputs.map((f) => (existsSync(join(dir, f)) ? readFileSync(join(dir, f), 'utf8') : null));
  assert.equal(j.status, n.status, `${what}: exit status (stderr: ${j.stderr})`);
  assert.ok(j.stderr.equals(n.stderr), `${what}: stderr differs\n--- native\n${n.stderr}\n--- node\n${j.stderr}`);
  assert.ok(sameButDigits(n.stdout.toString(), j.stdout.toString()),
    `${what}: stdout differs\n--- native\n${n.stdout.subarray(0, 3000)}\n--- node\n${j.stdout.subarray(0, 3000)}`);
  outputs.forEach((f, i) => assert.ok(nOut[i] !== null && jOut[i] !== null && sameButDigits(nOut[i], jOut[i]), `${what}: ${f} differs`));
  return { n, j };
}

/** The usage lines of commands only one CLI has (capture, app, send in Node). */
const ownCommands = /^ {2}(capture|app|send)\b.*\n/gm;

test('setup: inputs for both CLIs', { skip }, () => {
  copyFileSync(example('capture.csv'), join(dir, 'capture.csv'));
  copyFileSync(example('rig-session.csv'), join(dir, 'rig.csv'));
  writeFileSync(join(dir, 'bad.csv'), 'azimuth_deg,x,y\n0,1,2\n0,foo,3\n0,4,5,6\n');
  writeFileSync(join(dir, 'notjson.json'), '{"schema": "magcal.calibration", "K": [1, 2');
  writeFileSync(join(dir, 'empty.csv'), '');
});

test('--version, help and usage', { skip }, () => {
  // The program's usage: the same but for the lines of the commands only one CLI has.
  for (const args of [[], ['nosuch'], ['--help'], ['help']]) {
    const n = nat(args), j = js(args);
    assert.equal(j.status, n.status, args.join(' '));
    for (const k of ['stdout', 'stderr']) assert.equal(j[k].toString().replace(ownCommands, ''), n[k].toString().replace(ownCommands, ''), `${args.join(' ')}: ${k}`);
  }
  assert.match(js(['--help']).stdout.toString(), /^ {2}capture --port P\b/m);
  for (const args of [['--version'], ['version'], ['version', 'extra'], ['help', 'calibrate'], ['help', 'verify'],
    ['calibrate', '--help'], ['apply', '-h'], ['simulate', '--help'], ['verify', '--help'], ['evaluate', '--help'],
    ['completion'], ['completion', 'zsh'], ['version', '--errors', 'json', '--bogus']])
    same(args);
});

test('calibrate: text report, --json, --out, stdin, options', { skip }, () => {
  same(['calibrate', 'capture.csv']);
  same(['calibrate', 'capture.csv', '--json', '--out', 'cal.json'], { outputs: ['cal.json'] });
  same(['calibrate', '-', '--method', 'mse', '--fit', 'direct'], { input: readFileSync(join(dir, 'capture.csv')) });
  same(['calibrate', 'capture.csv', '--radius', 'unit', '--k-form', 'document', '--bias', 'harmonic', '--no-outliers']);
  same(['calibrate', 'capture.csv', '--rows', '2:1500', '--min-coverage', '30']);
  same(['calibrate', 'capture.csv', '--sets', 'turns']);
  same(['calibrate', 'rig.csv', '--document', '--json']);
});

test('calibrate: bad input, bad options and usage errors, as text and as --errors json', { skip }, () => {
  for (const errors of [[], ['--errors', 'json']]) {
    for (const args of [['bad.csv'], ['none.csv'], ['empty.csv'], ['capture.csv', '--bogus'], ['capture.csv', '--method', 'best'],
      ['capture.csv', '--min-coverage', '400'], ['capture.csv', '--outlier-sigma', '0'], ['capture.csv', '--radius', '-2'],
      ['capture.csv', '--radius', 'big'], ['capture.csv', '--max-iterations', '1e3'], ['capture.csv', '--rows', '9:3'],
      ['capture.csv', '--delimiter', '*'], ['capture.csv', '--x', '-1'], [], ['a.csv', 'b.csv'], ['capture.csv', '--json=yes'],
      ['capture.csv', '--out'], ['capture.csv', '--out', 'capture.csv'], ['capture.csv', '--out', 'nodir/cal.json']])
      same(['calibrate', ...args, ...errors]);
  }
  same(['calibrate', 'capture.csv', '--errors', 'xml']);
});

test('apply and verify', { skip }, () => {
  same(['calibrate', 'capture.csv', '--out', 'cal.json']);
  same(['calibrate', 'rig.csv', '--out', 'rigcal.json']);
  same(['apply', '--calibration', 'cal.json', 'capture.csv']);
  same(['apply', '--calibration', 'cal.json', '-', '--heading', '45'], { input: readFileSync(join(dir, 'capture.csv')) });
  same(['apply', '--calibration', 'cal.json', 'capture.csv', '--track', '--track-method', 'window']);
  same(['verify', '--calibration', 'rigcal.json', 'rig.csv', '--reference', 'encoder']);
  same(['verify', '--calibration', 'rigcal.json', 'rig.csv', '--reference', 'encoder', '--json', '--zero', 'azimuth', '--bins', '8']);
  for (const errors of [[], ['--errors', 'json']]) {
    for (const args of [['apply', 'capture.csv'], ['apply', '--calibration', 'none.json', 'capture.csv'],
      ['apply', '--calibration', 'notjson.json', 'capture.csv'], ['apply', '--calibration', 'cal.json', 'bad.csv'],
      ['apply', '--calibration', 'cal.json', 'capture.csv', '--heading', 'north'],
      ['apply', '--calibration', 'cal.json', 'capture.csv', '--track', '--heading', '0'],
      ['verify', '--calibration', 'rigcal.json', 'rig.csv'], ['verify', '--calibration', 'rigcal.json', 'rig.csv', '--reference', 'nope'],
      ['verify', '--calibration', 'rigcal.json', 'rig.csv', '--reference', 'encoder', '--zero', 'median'],
      ['verify', '--calibration', 'rigcal.json', 'rig.csv', '--reference', 'encoder', '--reference-scale', '0']])
      same([...args, ...errors]);
  }
});

test('simulate', { skip }, () => {
  same(['simulate', '--seed', '7', '--samples', '90', '--turns', '2']);
  same(['simulate', '--seed', '3', '--out', 'sim.csv', '--truth-out', 'truth.csv', '--truth', '--drift', '2'], { outputs: ['sim.csv', 'truth.csv'] });
  for (const args of [['--noise', '-1'], ['--seed', 'x'], ['--azimuths', ''], ['--rate-variation', '1'], ['--wobble', '30'], ['extra']])
    same(['simulate', ...args]);
});

/** Runs `args` in a fresh folder of its own for each CLI (a batch's out-dir would be the other's resume record), with the inputs copied in. */
function sameInFolders(name, args, outputs) {
  const run = (/** @type {'n' | 'j'} */ who) => {
    const cwd = join(dir, `${name}-${who}`);
    mkdirSync(cwd, { recursive: true });
    for (const f of ['capture.csv', 'rig.csv', 'bad.csv', 'session.json']) if (existsSync(join(dir, f))) copyFileSync(join(dir, f), join(cwd, f));
    const o = { cwd, maxBuffer: 64 << 20 };
    const r = who === 'n' ? spawnSync(/** @type {string} */ (native), args, o) : spawnSync(process.execPath, [bin, ...args], o);
    return { r, files: outputs.map((f) => (existsSync(join(cwd, f)) ? readFileSync(join(cwd, f), 'utf8') : null)) };
  };
  const n = run('n'), j = run('j');
  const what = `magcal ${args.join(' ')}`;
  assert.equal(j.r.status, n.r.status, `${what}: exit status (stderr: ${j.r.stderr})`);
  assert.ok(j.r.stderr.equals(n.r.stderr), `${what}: stderr differs\n--- native\n${n.r.stderr}\n--- node\n${j.r.stderr}`);
  assert.ok(sameButDigits(n.r.stdout.toString(), j.r.stdout.toString()), `${what}: stdout`);
  outputs.forEach((f, i) => assert.ok(n.files[i] !== null && j.files[i] !== null && sameButDigits(n.files[i], j.files[i]),
    `${what}: ${f} differs\n--- native\n${n.files[i]}\n--- node\n${j.files[i]}`));
  return { n, j };
}

test('batch: the same unit documents, summaries, messages and exit status', { skip }, () => {
  const T = '2026-12-24T12:00:00Z';
  const outputs = ['s.csv', 's.jsonl', 'cal/capture.json', 'cal/rig.json', 'cal/bad.json'];
  const args = ['batch', 'capture.csv', 'rig.csv', 'bad.csv', 'none.csv', '--out-dir', 'cal', '--summary', 's.csv',
    '--summary-jsonl', 's.jsonl', '--fixed-time', T, '--jobs', '1'];
  const { n } = sameInFolders('batch', args, outputs.slice(0, 4));
  const rows = n.files[0].trim().split('\n').map((l) => l.split(','));
  assert.deepEqual(rows.slice(1).map((r) => [r[0], r[13]]), [['capture', 'ok'], ['rig', 'ok'], ['bad', 'failed'], ['none', 'failed']]);
  assert.equal(n.r.status, 3);
  // A rerun: the Node CLI reads the resume record and the hashes as the native one does.
  sameInFolders('batch', args, outputs.slice(0, 4));
  assert.match(readFileSync(join(dir, 'batch-j', 's.csv'), 'utf8'), /\ncapture,capture\.csv,[0-9a-f]{64},.*,skipped,"unchanged since 2026-12-24T12:00:00Z/);
  for (const errors of [[], ['--errors', 'json']]) {
    for (const a of [['capture.csv', '--x', 'nope', '--summary', 'e.csv'], ['--manifest', 'none.csv'], [], ['capture.csv', '--min-grade', 'Z'], ['capture.csv', '--fixed-time', 'noon']])
      same(['batch', ...a, ...errors]);
  }
});

test('calibrate and batch: capture sessions, the page\'s export and bad ones', { skip }, () => {
  const page = readFileSync(fileURLToPath(new URL('../../tests/data/session-page.json', import.meta.url)), 'utf8');
  writeFileSync(join(dir, 'session.json'), page);
  const doc = JSON.parse(page);
  const b64 = (/** @type {number[]} */ v) => Buffer.from(new Float64Array(v).buffer).toString('base64');
  const column = (/** @type {string} */ text) => Array.from(new Float64Array(new Uint8Array(Buffer.from(text, 'base64')).buffer));
  /** @type {[string, (d: any) => void][]} */
  const edits = [
    ['schema', (d) => { d.schema = 'magcal.calibration'; }],
    ['version', (d) => { d.version = 2; }],
    ['lengths', (d) => { d.azimuths[1].y = b64(column(d.azimuths[1].y).slice(1)); }],
    ['nonfinite', (d) => { const x = column(d.azimuths[0].x); x[3] = Infinity; d.azimuths[0].x = b64(x); }],
    ['emptyset', (d) => { Object.assign(d.azimuths[2], { count: 0, x: '', y: '', t: '' }); }],
    ['noturn', (d) => { d.azimuths[3].selection = 5; }],
    ['cap', (d) => { d.options.maxSamplesPerAzimuth = 10; }],
    ['selection', (d) => { d.azimuths[0].selection = null; }],
  ];
  for (const [name, edit] of edits) {
    const d = structuredClone(doc);
    edit(d);
    writeFileSync(join(dir, `session-${name}.json`), JSON.stringify(d));
  }
  writeFileSync(join(dir, 'session-malformed.json'), page.slice(0, 500));
  same(['calibrate', 'session.json']);
  same(['calibrate', 'session.json', '--json', '--out', 'session-cal.json'], { outputs: ['session-cal.json'] });
  same(['calibrate', 'session.json', '--method', 'mse', '--fit', 'direct', '--document']);
  for (const errors of [[], ['--errors', 'json']])
    for (const name of [...edits.map(([n]) => n), 'malformed']) {
      const { n } = same(['calibrate', `session-${name}.json`, ...errors]);
      assert.equal(n.status, 1, `${name}: ${n.stderr}`);
    }
  const T = '2026-12-24T12:00:00Z';
  const { n } = sameInFolders('batch-session', ['batch', 'session.json', 'capture.csv', '--out-dir', 'cal', '--summary', 's.csv',
    '--fixed-time', T, '--jobs', '1'], ['s.csv', 'cal/session.json']);
  assert.equal(n.r.status, 0, n.r.stderr.toString());
});

test('what only one CLI has says so: --jobs above 1 in Node', { skip }, () => {
  const jobs = js(['batch', 'capture.csv', '--jobs', '2']);
  assert.equal(jobs.status, 2);
  assert.match(jobs.stderr.toString(), /^magcal batch: option --jobs: .* \(the Node CLI runs one unit at a time: --jobs 1; the native magcal runs units in parallel\)\n$/);
  assert.equal(nat(['capture', '--port', '/dev/null']).status, 2, 'the native CLI has no capture');
});

/** The rows of a batch database, read with sql.js (the Node CLI's SQLite). */
async function dbRows(/** @type {string} */ file) {
  const SQL = await (await import('sql.js')).default();
  const db = new SQL.Database(readFileSync(file));
  const q = (/** @type {string} */ sql) => db.exec(sql)[0]?.values ?? [];
  const out = {
    version: q('PRAGMA user_version')[0][0],
    runs: q('SELECT id, jobs, units, ok, skipped, low_grade, failed, finished_utc IS NOT NULL FROM runs ORDER BY id'),
    perUnitAndRun: q('SELECT unit, run_id, count(*) FROM calibrations GROUP BY unit, run_id ORDER BY run_id, unit'),
    rows: q('SELECT count(*) FROM calibrations')[0][0],
  };
  db.close();
  return out;
}

test('batch --db and history: one database, either CLI writes it and reads it, rows appended per run', { skip }, async () => {
  const cwd = join(dir, 'db');
  mkdirSync(cwd, { recursive: true });
  for (const f of ['capture.csv', 'rig.csv', 'bad.csv']) copyFileSync(join(dir, f), join(cwd, f));
  const o = { cwd, maxBuffer: 64 << 20 };
  const runN = (/** @type {string[]} */ a) => spawnSync(/** @type {string} */ (native), a, o);
  const runJ = (/** @type {string[]} */ a) => spawnSync(process.execPath, [bin, ...a], o);
  const T = '2026-12-24T12:00:00Z';
  const batch = (/** @type {string} */ db) => ['batch', 'capture.csv', 'rig.csv', 'bad.csv', 'none.csv', '--db', db, '--fixed-time', T, '--jobs', '1'];
  const units = ['bad', 'capture', 'none', 'rig'];
  // A database of each CLI's own: the same exit status, messages and rows.
  const n = runN(batch('native.sqlite')), j = runJ(batch('node.sqlite'));
  assert.equal(n.status, 3, `native batch: ${n.stderr}`);
  assert.equal(j.status, n.status, `node batch: ${j.stderr}`);
  assert.ok(j.stderr.equals(n.stderr), `stderr differs\n--- native\n${n.stderr}\n--- node\n${j.stderr}`);
  const rn = await dbRows(join(cwd, 'native.sqlite')), rj = await dbRows(join(cwd, 'node.sqlite'));
  assert.deepEqual(rj, rn, 'the same runs and rows');
  assert.equal(rn.version, 1);
  assert.deepEqual(rn.perUnitAndRun, units.map((u) => [u, 1, 1]), 'one row per unit and run');
  assert.deepEqual(rn.runs, [[1, 1, 4, 2, 0, 0, 2, 1]]);
  for (const unit of ['capture', 'bad']) {
    for (const extra of [[], ['--json']]) {
      // Each CLI's file, read by both: the same bytes; and the two files' histories agree but for last digits.
      const hn = runN(['history', unit, '--db', 'native.sqlite', ...extra]), hj = runJ(['history', unit, '--db', 'native.sqlite', ...extra]);
      assert.equal(hn.status, 0, `native history ${unit}: ${hn.stderr}`);
      assert.equal(hj.status, 0, `node history ${unit}: ${hj.stderr}`);
      assert.ok(hj.stdout.equals(hn.stdout), `history ${unit} ${extra} of the native file differs\n--- native\n${hn.stdout}\n--- node\n${hj.stdout}`);
      const gn = runN(['history', unit, '--db', 'node.sqlite', ...extra]), gj = runJ(['history', unit, '--db', 'node.sqlite', ...extra]);
      assert.ok(gj.stdout.equals(gn.stdout), `history ${unit} ${extra} of the Node file differs`);
      assert.ok(sameButDigits(hn.stdout.toString(), gn.stdout.toString().replaceAll('node.sqlite', 'native.sqlite')), `history ${unit} ${extra}: the two files`);
    }
  }
  // Appending: the native CLI to the Node file, then the Node CLI again (a rerun appends, as natively).
  assert.equal(runN(batch('node.sqlite')).status, 3);
  const again = runJ(batch('node.sqlite'));
  assert.equal(again.status, 3, `node rerun: ${again.stderr}`);
  const r3 = await dbRows(join(cwd, 'node.sqlite'));
  assert.equal(r3.runs.length, 3);
  assert.equal(r3.rows, 12);
  assert.deepEqual(r3.perUnitAndRun, [1, 2, 3].flatMap((run) => units.map((u) => [u, run, 1])));
  const hn = runN(['history', 'capture', '--db', 'node.sqlite']), hj = runJ(['history', 'capture', '--db', 'node.sqlite']);
  assert.ok(hj.stdout.equals(hn.stdout), 'history after the appends');
  assert.match(hj.stdout.toString(), /^unit capture: 3 calibration records in node\.sqlite\n/);
  assert.ok(!readdirSync(cwd).some((f) => f.endsWith('.tmp')), 'no temporary file left');
  // The errors of a file that is none, or not there, or a unit with no row: the same in both.
  for (const a of [['history', 'capture', '--db', 'none.sqlite'], ['history', 'capture', '--db', 'capture.csv'],
    ['history', 'u9', '--db', 'node.sqlite'], ['history', 'capture'], ['batch', 'capture.csv', '--db', 'capture.csv'],
    ['batch', 'capture.csv', '--db', 'nodir/x.sqlite']]) {
    const x = runN(a), y = runJ(a);
    assert.equal(y.status, x.status, `magcal ${a.join(' ')}: exit status (stderr: ${y.stderr})`);
    assert.ok(y.stderr.equals(x.stderr), `magcal ${a.join(' ')}: stderr differs\n--- native\n${x.stderr}\n--- node\n${y.stderr}`);
  }
});

test('the Node CLI does not overwrite a database another writer changed meanwhile', async () => {
  const { loadSqliteBridge } = await import('../src/cli/sqlite-db.js');
  const b = await loadSqliteBridge();
  const cwd = mkdtempSync(join(tmpdir(), 'magcal-db-'));
  const file = join(cwd, 'x.sqlite');
  const { handle } = b.call({ op: 'open', path: file, write: true });
  assert.deepEqual(b.call({ op: 'exec', handle, sql: 'CREATE TABLE t (a REAL)' }), {});
  assert.deepEqual(b.call({ op: 'query', handle, sql: 'INSERT INTO t VALUES (?)', params: [0.1] }), { rows: [] });
  assert.deepEqual(b.call({ op: 'save', handle }), {});
  assert.deepEqual(b.call({ op: 'query', handle, sql: 'SELECT a, typeof(a) FROM t', params: [] }), { rows: [[0.1, 'real']] });
  writeFileSync(file, 'another writer');
  const r = b.call({ op: 'save', handle });
  assert.match(r.error, /changed since this run read it .*: not overwritten; this run's database is .*x\.sqlite\.\d+\.tmp$/);
  assert.equal(readFileSync(file, 'utf8'), 'another writer');
  b.call({ op: 'close', handle });
  assert.match(b.call({ op: 'open', path: join(cwd, 'none.sqlite'), write: false }).error, /unable to open database file/);
});
