// magcal capture end to end against a real pseudo-terminal pair (socat):
// a rig that prints its azimuth column, at 115200 baud, with --progress
// json and --calibrate; a person pressing Enter, then Ctrl-C (SIGINT)
// keeping every sample; magcal calibrate reading the saved sessions.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, existsSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { CaptureSession } from '../src/capture/node.js';
import { m } from './helpers/setup.js';
import { socatMissing, startPtyPair, writePaced } from './helpers/pty.js';
import { bin, startCli } from './helpers/cli.js';

const skip = socatMissing();
const sim = m.simulate({ seed: 31 });
const enc = (t) => new TextEncoder().encode(t);
const sets = sim.sets.map((s) => ({ azimuthDeg: s.azimuthDeg, x: s.x, y: s.y }));
const run = (args) => spawnSync(process.execPath, [bin, ...args], { encoding: 'utf8' });

test('magcal capture --azimuth-column --progress json --calibrate over a pty; magcal calibrate SESSION.json gives the same calibration',
  { skip, timeout: 120_000 }, async () => {
    const dir = mkdtempSync(join(tmpdir(), 'magcal-cli-cap-'));
    const pty = await startPtyPair(join(dir, 'dev'), join(dir, 'port'));
    const out = join(dir, 'session.json'), calOut = join(dir, 'cal.json');
    const cli = startCli(['capture', '--port', pty.port, '--baud', '115200', '--azimuth-column', 'az', '--out', out,
      '--progress', 'json', '--idle', '1.5', '--calibrate', '--calibration-out', calOut]);
    try {
      const open = await cli.waitEvent((e) => e.event === 'open');
      assert.deepEqual([open.port, open.baudRate, open.connection], [pty.port, 115200, 1]);
      // A rig printing "az,x,y" with a header, at 11520 B/s.
      const lines = ['az,x,y'];
      for (const s of sim.sets) for (let i = 0; i < s.x.length; i++) lines.push(`${s.azimuthDeg},${s.x[i]},${s.y[i]}`);
      const w = await writePaced(pty.device, enc(lines.join('\n') + '\n'));
      assert.ok(w.seconds > 2.5, `${w.bytes} B paced over ${w.seconds.toFixed(2)} s`);
      const r = await cli.exit;
      assert.equal(r.code, 0, r.stderr);
    } finally {
      // A failed test must not leave the CLI waiting for its port (the test file would never end).
      if (cli.child.exitCode === null) cli.child.kill('SIGKILL');
      await pty.stop();
    }
    const ev = cli.events;
    const kinds = new Set(ev.map((e) => e.event));
    for (const k of ['open', 'azimuth', 'coverage', 'turn', 'status', 'saved', 'calibrated', 'end']) assert.ok(kinds.has(k), `a '${k}' event`);
    assert.deepEqual(ev.filter((e) => e.event === 'azimuth').map((e) => e.azimuthDeg), [0, 45, 90, 135, 180, 225, 270, 315]);
    assert.ok(ev.filter((e) => e.event === 'azimuth').every((e) => e.how === 'column'));
    assert.deepEqual(ev.filter((e) => e.event === 'turn').map((e) => e.azimuthDeg), [0, 45, 90, 135, 180, 225, 270, 315]);
    const end = ev.at(-1);
    assert.equal(end.event, 'end');
    assert.equal(end.reason, 'idle');
    assert.equal(end.samples, 8 * 360);
    assert.equal(end.saved, true);
    // The session file holds every sample bit for bit...
    const session = CaptureSession.fromJSON(m, readFileSync(out, 'utf8'));
    assert.deepEqual(session.azimuthsDeg, [0, 45, 90, 135, 180, 225, 270, 315]);
    for (const s of sim.sets) assert.deepEqual(Array.from(session.samples(s.azimuthDeg).x), Array.from(s.x));
    for (const s of sim.sets) assert.deepEqual(Array.from(session.samples(s.azimuthDeg).y), Array.from(s.y));
    assert.equal(session.calibrationCurrent, true);
    session.close();
    // ...and the calibration is calibrate() on them, in the event, the file and from magcal calibrate.
    const want = m.calibrate(sets);
    const calEv = ev.find((e) => e.event === 'calibrated');
    assert.deepEqual(calEv.K, want.K);
    assert.deepEqual(calEv.b, want.b);
    const fromFile = JSON.parse(readFileSync(calOut, 'utf8'));
    const c = run(['calibrate', out, '--json']);
    assert.equal(c.status, 0, c.stderr);
    const fromCli = JSON.parse(c.stdout);
    for (const doc of [fromFile, fromCli]) {
      assert.equal(doc.schema, 'magcal.calibration');
      assert.deepEqual(JSON.stringify(doc.K ?? doc.calibration?.K), JSON.stringify(JSON.parse(JSON.stringify(want.K))));
    }
    // The same document; the capture writes it with the JS package's writer
    // (calibrationToJSON), magcal calibrate with the C++ one, which spells
    // whole numbers 1.0 where JS prints 1.
    assert.deepEqual(JSON.parse(c.stdout), JSON.parse(readFileSync(calOut, 'utf8')), 'magcal calibrate SESSION.json writes the same document');
    const text = run(['calibrate', out]);
    assert.equal(text.status, 0, text.stderr);
    // A session was not read from text: the report says so instead of counting lines.
    assert.match(text.stdout, new RegExp(`input: ${8 * 360} samples in 8 azimuth sets \\(not read from text\\)`));
    assert.doesNotMatch(text.stdout, / lines: /);
  });

test('magcal capture: Enter moves to the next azimuth, Ctrl-C (SIGINT) saves every sample so far', { skip, timeout: 120_000 }, async () => {
  const dir = mkdtempSync(join(tmpdir(), 'magcal-cli-int-'));
  const pty = await startPtyPair(join(dir, 'dev'), join(dir, 'port'));
  const out = join(dir, 'session.json');
  const cli = startCli(['capture', '--port', pty.port, '--azimuths', '0,90,180,270', '--out', out, '--progress', 'json']);
  const xy = (s, a, b) => Array.from(s.x.subarray(a, b), (x, i) => `${x},${s.y[a + i]}\n`).join('');
  let r;
  try {
    await cli.waitEvent((e) => e.event === 'open');
    const first = await cli.waitEvent((e) => e.event === 'azimuth');
    assert.deepEqual([first.azimuthDeg, first.index, first.of, first.how], [0, 0, 4, 'start']);
    // The first azimuth: a full turn (a device without a header prints x,y).
    // The port was opened mid-stream as far as it knows: the first line
    // might be the tail of one, so it is dropped (as openSerialCapture does).
    await writePaced(pty.device, enc(xy(sim.sets[0], 0, 360)));
    await cli.waitEvent((e) => e.event === 'status' && e.samples === 359);
    await cli.waitEvent((e) => e.event === 'prompt' && e.azimuthDeg === 0);
    cli.child.stdin.write('\n');
    const next = await cli.waitEvent((e) => e.event === 'azimuth' && e.azimuthDeg === 90);
    assert.equal(next.how, 'enter');
    await cli.waitEvent((e) => e.event === 'saved' && e.why === 'azimuth' && e.samples === 359);
    // Half a turn at 90 degrees, then Ctrl-C.
    await writePaced(pty.device, enc(xy(sim.sets[2], 0, 180)));
    await cli.waitEvent((e) => e.event === 'status' && e.samples === 539);
    cli.child.kill('SIGINT');
    r = await cli.exit;
  } finally {
    if (cli.child.exitCode === null && !r) cli.child.kill('SIGKILL');
    await pty.stop();
  }
  assert.equal(r.code, 0, r.stderr);
  const end = cli.events.at(-1);
  assert.deepEqual([end.event, end.reason, end.samples, end.saved], ['end', 'interrupted', 539, true]);
  assert.deepEqual(end.azimuths.map((a) => [a.azimuthDeg, a.samples, a.turns]), [[0, 359, 1], [90, 180, 0]]);
  assert.ok(existsSync(out) && !existsSync(`${out}.tmp`));
  const session = CaptureSession.fromJSON(m, readFileSync(out, 'utf8'));
  assert.deepEqual(session.azimuthsDeg, [0, 90], 'the azimuths not reached are not saved');
  assert.deepEqual(Array.from(session.samples(0).x), Array.from(sim.sets[0].x.subarray(1)));
  assert.deepEqual(Array.from(session.samples(90).y), Array.from(sim.sets[2].y.subarray(0, 180)));
  assert.equal(session.currentAzimuthDeg, 90);
  session.close();
  // An unfinished session names what is missing.
  const c = run(['calibrate', out]);
  assert.equal(c.status, 1);
  assert.match(c.stderr, /magcal calibrate: .*session\.json: no complete turn yet at azimuth 90° \(180 samples, \d+° covered\).*\(INSUFFICIENT_COVERAGE\)/);
});

test('magcal capture --x --y --delimiter picks named columns; --no-reconnect ends at the disconnect', { skip, timeout: 120_000 }, async () => {
  const dir = mkdtempSync(join(tmpdir(), 'magcal-cli-cols-'));
  const pty = await startPtyPair(join(dir, 'dev'), join(dir, 'port'));
  const out = join(dir, 'session.json');
  const cli = startCli(['capture', '--port', pty.port, '--azimuth-column', 'az', '--x', 'mag_x', '--y', 'mag_y',
    '--delimiter', ';', '--no-reconnect', '--out', out, '--progress', 'json']);
  let r;
  try {
    await cli.waitEvent((e) => e.event === 'open');
    // y before x and a column between them: only the names place them.
    const lines = ['az;mag_y;temp;mag_x'];
    for (const s of sim.sets.slice(0, 2)) for (let i = 0; i < s.x.length; i++) lines.push(`${s.azimuthDeg};${s.y[i]};21.5;${s.x[i]}`);
    await writePaced(pty.device, enc(lines.join('\n') + '\n'));
    await cli.waitEvent((e) => e.event === 'status' && e.samples === 2 * 360);
    await pty.stop();
    r = await cli.exit;
  } finally {
    if (cli.child.exitCode === null && !r) cli.child.kill('SIGKILL');
    await pty.stop();
  }
  assert.equal(r.code, 0, r.stderr);
  assert.ok(cli.events.some((e) => e.event === 'disconnect'), 'the disconnect is reported');
  assert.ok(!cli.events.some((e) => e.event === 'open' && e.connection === 2), 'no reconnection');
  const end = cli.events.at(-1);
  assert.deepEqual([end.event, end.reason, end.samples], ['end', 'port-closed', 2 * 360]);
  const session = CaptureSession.fromJSON(m, readFileSync(out, 'utf8'));
  for (const s of sim.sets.slice(0, 2)) {
    assert.deepEqual(Array.from(session.samples(s.azimuthDeg).x), Array.from(s.x));
    assert.deepEqual(Array.from(session.samples(s.azimuthDeg).y), Array.from(s.y));
  }
  session.close();
});

test('magcal capture: usage errors', () => {
  for (const [args, msg] of [
    [['capture', '--out', 'x.json'], /--port PATH is required/],
    [['capture', '--port', '/dev/null'], /--out FILE.json is required/],
    [['capture', '--port', 'p', '--out', 'o', '--azimuths', '0,90', '--azimuth-column', 'az'], /not both/],
    [['capture', '--port', 'p', '--out', 'o', '--progress', 'xml'], /--progress: 'xml' is not json/],
    [['capture', '--port', 'p', '--out', 'o', '--baud', 'fast'], /--baud: 'fast' is not an integer/],
    [['capture', '--port', 'p', '--out', 'o', '--bogus'], /unknown option --bogus/],
  ]) {
    const r = run(args);
    assert.equal(r.status, 2, `${args.join(' ')}: ${r.stderr}`);
    assert.match(r.stderr, msg);
  }
  const r = run(['capture', '--port', '/nonexistent/tty', '--out', join(tmpdir(), 'never.json')]);
  assert.equal(r.status, 1);
  assert.match(r.stderr, /magcal capture: \/nonexistent\/tty: cannot open: .*No such file or directory/);
});

test('magcal capture --calibrate at a terminal prints the report magcal calibrate SESSION.json prints', { skip, timeout: 120_000 }, async () => {
  const dir = mkdtempSync(join(tmpdir(), 'magcal-cli-text-'));
  const pty = await startPtyPair(join(dir, 'dev'), join(dir, 'port'));
  const out = join(dir, 'session.json');
  const cli = startCli(['capture', '--port', pty.port, '--azimuth-column', 'az', '--out', out, '--idle', '1.5', '--calibrate']);
  let r;
  try {
    // Text mode has no events: the port is open once stderr says so.
    await new Promise((resolve, reject) => {
      let seen = '';
      cli.child.stderr.on('data', (d) => { seen += d; if (seen.includes(' open at ')) resolve(undefined); });
      cli.child.on('close', () => reject(new Error(`the CLI exited before opening the port: ${seen}`)));
    });
    const lines = ['az,x,y'];
    for (const s of sim.sets) for (let i = 0; i < s.x.length; i++) lines.push(`${s.azimuthDeg},${s.x[i]},${s.y[i]}`);
    await writePaced(pty.device, enc(lines.join('\n') + '\n'));
    r = await cli.exit;
  } finally {
    if (cli.child.exitCode === null && !r) cli.child.kill('SIGKILL');
    await pty.stop();
  }
  assert.equal(r.code, 0, r.stderr);
  const c = run(['calibrate', out]);
  assert.equal(c.status, 0, c.stderr);
  assert.match(r.stdout, /^magcal calibration of .*session\.json\ninput: 2880 samples in 8 azimuth sets/);
  assert.equal(r.stdout, c.stdout, 'the title and the report are the C++ CLI\'s');
});
