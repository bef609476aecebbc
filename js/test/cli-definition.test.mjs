// One definition of the command line (cli/commands.json) drives both CLIs:
// the same usage, the same options, choices that are the core's own names,
// errors as JSON objects (--errors json) and a bash completion generated
// from it. The native CLI is compared when MAGCAL_NATIVE_CLI names it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { createMagcal } from '../src/index.node.js';

const bin = fileURLToPath(new URL('../bin/magcal.js', import.meta.url));
const native = process.env.MAGCAL_NATIVE_CLI;
const definition = JSON.parse(readFileSync(new URL('../../cli/commands.json', import.meta.url), 'utf8'));
const forCli = (cli) => (e) => typeof e !== 'object' || (e.only ?? cli) === cli;
const shared = definition.commands.filter((c) => !c.only && !c.own_options).map((c) => c.name);

const js = (args, input) => spawnSync(process.execPath, [bin, ...args], { encoding: 'utf8', input });
const nat = (args, input) => spawnSync(/** @type {string} */ (native), args, { encoding: 'utf8', input });
const camel = (snake) => snake.replace(/_([a-zA-Z])/g, (_, c) => c.toUpperCase());

test('the packaged definition is the repository one', () => {
  const dist = readFileSync(new URL('../dist/commands.json', import.meta.url), 'utf8');
  assert.equal(dist, readFileSync(new URL('../../cli/commands.json', import.meta.url), 'utf8'), 'run scripts/build-wasm.sh');
});

test('every command of the definition answers --help with its options, and only those', () => {
  for (const c of definition.commands.filter(forCli('node'))) {
    const r = js(['help', c.name]);
    assert.equal(r.status, 0, `${c.name}: ${r.stderr}`);
    if (c.own_options) continue;
    const synopsis = [c.synopsis].flat().map((l, i) => `${i === 0 ? 'usage:' : '      '} magcal ${l}\n`).join('');
    assert.ok(r.stdout.startsWith(synopsis), `${c.name}: ${r.stdout.split('\n')[0]}`);
    const listed = [...r.stdout.matchAll(/(?:^|\s)--([a-z][a-z-]*)/g)].map((m) => m[1]);
    for (const o of [...c.options, ...definition.global_options].filter(forCli('node')))
      assert.ok(listed.includes(o.name), `${c.name} --help lists --${o.name}`);
  }
  const top = js(['help']).stdout;
  for (const c of definition.commands.filter(forCli('node'))) assert.match(top, new RegExp(`^  ${c.name}\\b`, 'm'));
  for (const c of definition.commands.filter((e) => e.only === 'native')) assert.doesNotMatch(top, new RegExp(`^  ${c.name}\\b`, 'm'));
});

test('only evaluate parses its own options; app and send are declared', () => {
  assert.deepEqual(definition.commands.filter((c) => c.own_options).map((c) => c.name), ['evaluate']);
  const app = js(['help', 'app']);
  assert.equal(app.status, 0, app.stderr);
  assert.match(app.stdout, /^usage: magcal app \[--port N\] \[--host ADDR\] \[--open\]\n {7}magcal app --build DIR\n/);
  for (const o of ['port N', 'host ADDR', 'open', 'build DIR', 'errors text\\|json']) assert.match(app.stdout, new RegExp(`^  --${o}\\b`, 'm'), `app --${o}`);
  const send = js(['help', 'send']);
  assert.equal(send.status, 0, send.stderr);
  assert.match(send.stdout, /^usage: magcal send --port PATH --calibration FILE\.json \[options\]\n/);
  for (const o of ['port PATH', 'calibration FILE\\.json', 'baud N', 'id ID', 'encoding magcal\\|motioncal', 'timeout MS', 'no-read-back', 'dry-run'])
    assert.match(send.stdout, new RegExp(`^  --${o}\\b`, 'm'), `send --${o}`);
  assert.equal(js(['send', '--help']).stdout, send.stdout);
  // The definition's strict rules and messages, with the usage after a usage error.
  let r = js(['app', '--nope']);
  assert.equal(r.status, 2);
  assert.ok(r.stderr.startsWith(`magcal app: unknown option --nope\n${app.stdout}`), r.stderr);
  r = js(['app', 'extra']);
  assert.equal(r.status, 2);
  assert.match(r.stderr, /^magcal app: unexpected argument 'extra'$/m);
  r = js(['app', '--open=yes']);
  assert.match(r.stderr, /^magcal app: option --open takes no value$/m);
  r = js(['app', '--build', 'out', '--port', '1']);
  assert.equal(r.status, 2);
  assert.match(r.stderr, /--build writes files: it takes no --port, --host or --open/);
  r = js(['app', '--port', 'http', '--errors', 'json']);
  assert.equal(r.status, 2);
  assert.deepEqual(JSON.parse(r.stderr), { command: 'app', code: 'USAGE_ERROR', message: "option --port: 'http' is not an integer", file: null, line: null });
  r = js(['send', '--calibration']);
  assert.equal(r.status, 2);
  assert.match(r.stderr, /^magcal send: option --calibration needs a value\nusage: magcal send /);
});

/** The options of a command that set a core enum by its names (not --radius, whose value may be a number). */
const enumOptions = (m, c) => c.options.filter((o) => o.option && !o.number_option && m.optionNames[camel(o.option)]);

test('choices of enum options are exactly the core\'s names, in each CLI\'s usage and completion', async () => {
  const m = await createMagcal();
  let checked = 0;
  for (const [cli, run] of [['node', js], ...(native ? [['native', nat]] : [])]) {
    const script = run(['completion', 'bash']).stdout;
    for (const c of definition.commands.filter((x) => x.options && !x.only)) {
      const usage = run([c.name, '--help']).stdout.split('\n');
      for (const o of enumOptions(m, c)) {
        const names = m.optionNames[camel(o.option)];
        assert.equal(o.choices, undefined, `${c.name} --${o.name}: the definition restates the core's names`);
        assert.ok(usage.some((l) => l.startsWith(`  --${o.name} ${names.join('|')} `)), `${cli} ${c.name} --help: --${o.name} ${names.join('|')}`);
        assert.deepEqual(complete(script, ['magcal', c.name, `--${o.name}`, '']), names, `${cli} completion: ${c.name} --${o.name}`);
        checked++;
      }
    }
  }
  assert.ok(checked >= 8, `${checked} enum options checked`);
});

test('both CLIs take exactly the choices of enum options: the others, the core\'s hidden ones too, refused alike', async () => {
  const m = await createMagcal();
  const calibrate = definition.commands.find((c) => c.name === 'calibrate');
  const script = js(['completion', 'bash']).stdout;
  let checked = 0;
  for (const o of enumOptions(m, calibrate)) {
    const names = m.optionNames[camel(o.option)];
    // document_raw: the core's hidden k_form, for its own tests (it once passed the native CLI only).
    for (const bad of ['nope', 'document_raw']) {
      if (names.includes(bad)) continue;
      const args = ['calibrate', 'no-such-input.csv', `--${o.name}`, bad];
      const r = js(args);
      assert.equal(r.status, 2, args.join(' '));
      const listed = r.stderr.match(/\(([^)]*)\)\n/);
      assert.ok(listed, r.stderr);
      assert.deepEqual(listed[1].split(', '), names, `--${o.name}: the message lists the core's names, in its order`);
      assert.deepEqual(listed[1].split(', '), complete(script, ['magcal', 'calibrate', `--${o.name}`, '']), `--${o.name}: what completion offers`);
      if (native) {
        const n = nat(args);
        assert.equal(n.status, 2, `native ${args.join(' ')}`);
        assert.equal(n.stderr, r.stderr, `native ${args.join(' ')}`);
      }
      checked++;
    }
  }
  assert.ok(checked >= 8, `${checked} refusals checked`);
});

test('every choice the completion offers after a calibrate option is taken by both CLIs', () => {
  const calibrate = definition.commands.find((c) => c.name === 'calibrate');
  let checked = 0;
  for (const [cli, run] of [['node', js], ...(native ? [['native', nat]] : [])]) {
    const script = run(['completion', 'bash']).stdout;
    for (const o of calibrate.options.filter((x) => 'value' in x && x.complete !== 'file')) {
      for (const word of complete(script, ['magcal', 'calibrate', `--${o.name}`, ''])) {
        // The options are checked before the input is read: a choice taken ends at the missing file.
        const r = run(['calibrate', 'no-such-input.csv', `--${o.name}`, word]);
        assert.equal(r.status, 1, `${cli} calibrate --${o.name} ${word}: ${r.stderr}`);
        assert.match(r.stderr, /no-such-input\.csv/, `${cli} calibrate --${o.name} ${word}`);
        checked++;
      }
    }
  }
  assert.ok(checked >= 20, `${checked} offered choices checked`);
});

test('an option the definition does not declare is refused with the same message', () => {
  const r = js(['calibrate', 'x.csv', '--nope']);
  assert.equal(r.status, 2);
  assert.match(r.stderr, /^magcal calibrate: unknown option --nope\nusage: magcal calibrate INPUT/);
});

test('--errors json: one JSON object per error with code, message, file and line', () => {
  const dir = mkdtempSync(join(tmpdir(), 'magcal-errors-'));
  const file = join(dir, 'bad.csv');
  writeFileSync(file, 'x,y\n1,2\nfoo,3\n4,5,6\n');
  const r = js(['calibrate', file, '--errors', 'json']);
  assert.equal(r.status, 1);
  const lines = r.stderr.trim().split('\n').map((l) => JSON.parse(l));
  assert.deepEqual(lines.map((e) => [e.command, e.code, e.file, e.line]), [
    ['calibrate', 'PARSE_ERROR', file, 3],
    ['calibrate', 'PARSE_ERROR', file, 4],
    ['calibrate', 'TOO_FEW_SAMPLES', file, null],
  ]);
  assert.match(lines[0].message, /'foo' is not a finite decimal number/);
  assert.doesNotMatch(lines[2].message, /\(TOO_FEW_SAMPLES\)$/, 'the code moved out of the message');
  const usage = js(['calibrate', '--errors=json', '--bogus', file]);
  assert.equal(usage.status, 2);
  assert.deepEqual(JSON.parse(usage.stderr), { command: 'calibrate', code: 'USAGE_ERROR', message: 'unknown option --bogus', file: null, line: null });
  const missing = js(['apply', '--calibration', join(dir, 'none.json'), file, '--errors', 'json']);
  const e = JSON.parse(missing.stderr.trim().split('\n')[0]);
  assert.equal(e.file, join(dir, 'none.json'));
  assert.equal(js(['calibrate', file, '--errors', 'xml']).status, 2);
  if (native) {
    for (const args of [['calibrate', file, '--errors', 'json'], ['calibrate', '--errors=json', '--bogus', file]]) {
      const n = nat(args), j = js(args);
      assert.equal(j.stderr, n.stderr, args.join(' '));
      assert.equal(j.status, n.status);
    }
  }
});

test('both CLIs print the same usage for every shared command', { skip: !native && 'MAGCAL_NATIVE_CLI not set' }, () => {
  for (const name of shared) assert.equal(js([name, '--help']).stdout, nat([name, '--help']).stdout, name);
});

/** The words bash completion offers after `words` (the last one being completed). */
function complete(script, words) {
  const cword = words.length - 1;
  const sh = `${script}\nCOMP_WORDS=(${words.map((w) => `'${w}'`).join(' ')}); COMP_CWORD=${cword}; _magcal; printf '%s\\n' "\${COMPREPLY[@]}"`;
  const r = spawnSync('bash', ['-c', sh], { encoding: 'utf8', cwd: tmpdir() });
  assert.equal(r.status, 0, r.stderr);
  return r.stdout.split('\n').filter(Boolean);
}

test('the packaged completion is the Node CLI\'s own output', () => {
  const packaged = readFileSync(new URL('../dist/magcal.bash', import.meta.url), 'utf8');
  assert.equal(packaged, js(['completion', 'bash']).stdout, 'run scripts/build-wasm.sh');
});

test('bash completion from the definition: commands, options, choices', () => {
  const r = js(['completion', 'bash']);
  assert.equal(r.status, 0, r.stderr);
  const script = r.stdout;
  assert.deepEqual(complete(script, ['magcal', 'ca']), ['calibrate', 'capture']);
  assert.deepEqual(complete(script, ['magcal', 'calibrate', '--method', '']), ['mse', 'traditional', 'joint']);
  const calibrate = definition.commands.find((c) => c.name === 'calibrate');
  const all = complete(script, ['magcal', 'calibrate', '--']).sort();
  const expected = ['--help', ...[...calibrate.options, ...definition.global_options].filter(forCli('node')).map((o) => `--${o.name}`)].sort();
  assert.deepEqual(all, expected);
  assert.deepEqual(complete(script, ['magcal', 'capture', '--progress', '']), ['json']);
  assert.deepEqual(complete(script, ['magcal', 'completion', '']), ['bash']);
  assert.deepEqual(complete(script, ['magcal', 'app', '--']).sort(), ['--build', '--errors', '--help', '--host', '--open', '--port']);
  assert.deepEqual(complete(script, ['magcal', 'send', '--']).sort(),
    ['--baud', '--calibration', '--dry-run', '--encoding', '--errors', '--help', '--id', '--no-read-back', '--port', '--timeout']);
  assert.deepEqual(complete(script, ['magcal', 'send', '--encoding', '']), ['magcal', 'motioncal']);
  assert.deepEqual(complete(script, ['magcal', 'send', '--baud', '']), [], 'a free value');
  if (native) {
    const n = nat(['completion', 'bash']).stdout;
    assert.deepEqual(complete(n, ['magcal', 'ev']), ['evaluate']);
    assert.deepEqual(complete(n, ['magcal', 'ca']), ['calibrate'], 'the native CLI has no capture');
  }
});
