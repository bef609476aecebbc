// Real serial ports through the `serialport` package, against a real
// pseudo-terminal pair (socat): a writer streams a simulated 8-azimuth
// capture at 115200 baud (11520 B/s), the device vanishes mid-line and
// comes back, and the session's calibration equals calibrate() on exactly
// the complete lines the port delivered.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { CaptureSession, openSerialPortCapture, captureSerialPort } from '../../src/capture/node.js';
import { serialPortOptions, loadSerialPort } from '../../src/capture/serialport.js';
import { m } from './fixtures.js';
import { socatMissing, startPtyPair, writePaced, sttyOf, waitFor } from '../helpers/pty.js';

const skip = socatMissing();
const sim = m.simulate({ seed: 23 });
const enc = (t) => new TextEncoder().encode(t);

/** What the rig prints: a header, then azimuth_deg,x,y (the simulator's counts are integers). */
function rigText() {
  const lines = ['azimuth_deg,x,y'];
  for (const s of sim.sets) for (let i = 0; i < s.x.length; i++) lines.push(`${s.azimuthDeg},${s.x[i]},${s.y[i]}`);
  return lines.join('\n') + '\n';
}

/** The samples of the complete data lines of `text` (a piece that starts and ends at line boundaries), per azimuth. */
function linesToSets(text) {
  const by = new Map();
  for (const l of text.split('\n')) {
    if (!/^-?\d/.test(l)) continue;
    const [a, x, y] = l.split(',').map(Number);
    if (!by.has(a)) by.set(a, { azimuthDeg: a, x: [], y: [] });
    by.get(a).x.push(x), by.get(a).y.push(y);
  }
  return [...by.values()];
}

test('serialport: line settings reach the tty (stty), options are checked', { skip, timeout: 30_000 }, async () => {
  const dir = mkdtempSync(join(tmpdir(), 'magcal-pty-'));
  const pty = await startPtyPair(join(dir, 'dev'), join(dir, 'port'));
  const session = new CaptureSession(m);
  try {
    const c = await openSerialPortCapture(pty.port, { session, baudRate: 115200 });
    const s = sttyOf(pty.port);
    assert.match(s, /speed 115200 baud/);
    assert.match(s, /(^|\s)cs8(\s|;)/);
    assert.match(s, /(^|\s)-parenb(\s|;)/);
    assert.match(s, /(^|\s)-cstopb(\s|;)/);
    assert.match(s, /(^|\s)-crtscts(\s|;)/);
    assert.equal((await c.close()).reason, 'closed');

    // A Linux pty keeps the speed, stop bits and flow control but forces
    // cs8 -parenb (drivers/tty/pty.c), so data bits and parity are checked
    // where they are handed to serialport.
    const Real = await loadSerialPort();
    const seen = [];
    class Recording extends Real { constructor(o) { seen.push(o); super(o); } }
    const c2 = await openSerialPortCapture(pty.port, {
      session, baudRate: 9600, serialOptions: { dataBits: 7, parity: 'even', stopBits: 2, flowControl: 'hardware' }, SerialPort: Recording,
    });
    const s2 = sttyOf(pty.port);
    assert.match(s2, /speed 9600 baud/);
    assert.match(s2, /(^|\s)cstopb(\s|;)/);
    assert.match(s2, /(^|\s)crtscts(\s|;)/);
    assert.deepEqual(seen, [{ path: pty.port, autoOpen: false, baudRate: 9600, dataBits: 7, stopBits: 2, parity: 'even', rtscts: true }]);
    await c2.close();
  } finally {
    session.close();
    await pty.stop();
  }
  await assert.rejects(openSerialPortCapture(join(dir, 'nothing'), { session: new CaptureSession(m) }), /nothing|ENOENT|No such file/);
  assert.throws(() => serialPortOptions({ baudRate: 0 }), /baudRate must be a positive integer/);
  assert.throws(() => serialPortOptions({ serialOptions: { parity: 'maybe' } }), /parity must be/);
  assert.deepEqual(serialPortOptions({}), { baudRate: 115200, dataBits: 8, stopBits: 1, parity: 'none', rtscts: false });
});

test('serialport: 8 azimuths at 115200 baud over a pty, the device vanishes mid-line and comes back; calibration = calibrate() on the delivered lines',
  { skip, timeout: 120_000 }, async () => {
    const dir = mkdtempSync(join(tmpdir(), 'magcal-pty-'));
    const device = join(dir, 'dev'), port = join(dir, 'port');
    const text = rigText();
    // The cut: inside the y number of a line of the 4th azimuth, so the
    // partial line still parses as numbers (-1234 cut to -12) and must be dropped.
    const lineStart = text.indexOf('\n135,', Math.floor(text.length * 0.45)) + 1;
    const lineEnd = text.indexOf('\n', lineStart);
    const cut = lineEnd - 2;
    // The device prints on while unplugged: 2 lines are lost, and the port
    // comes back one character into an azimuth field ("135,..." read as
    // "35,...", a valid line with a wrong azimuth unless it is dropped).
    let resume = lineEnd + 1;
    for (let k = 0; k < 2; k++) resume = text.indexOf('\n', resume) + 1;
    resume += 1;
    const expected = linesToSets(text.slice(0, text.lastIndexOf('\n', cut) + 1) + text.slice(text.indexOf('\n', resume) + 1));
    const expectedBefore = linesToSets(text.slice(0, text.lastIndexOf('\n', cut) + 1)).reduce((n, s) => n + s.x.length, 0);
    const total = expected.reduce((n, s) => n + s.x.length, 0);
    assert.equal(total, sim.sets.length * 360 - 4, 'the cut line, 2 lost lines and the partial first line after the resume are missing');

    let pty = await startPtyPair(device, port);
    const session = new CaptureSession(m);
    const link = await captureSerialPort(port, { session, baudRate: 115200, retryMs: 100 });
    const events = [];
    link.addEventListener('disconnect', (e) => events.push(['disconnect', e.detail.result.reason, e.detail.result.samples]));
    link.addEventListener('open', (e) => events.push(['open', e.detail.connection]));
    try {
      assert.match(sttyOf(port), /speed 115200 baud/);
      const w1 = await writePaced(device, enc(text.slice(0, cut)), { bytesPerSecond: 11520 });
      assert.ok(w1.seconds > (cut / 11520) * 0.95, `paced: ${w1.bytes} B in ${w1.seconds.toFixed(2)} s`);
      await waitFor(() => session.totalSamples >= expectedBefore, `the ${expectedBefore} complete lines before the cut (have ${session.totalSamples})`);
      await new Promise((r) => setTimeout(r, 200));
      // Unplug: the pty pair goes away under the open port.
      await pty.stop();
      await waitFor(() => events.some((e) => e[0] === 'disconnect'), 'the capture to see the disconnect');
      assert.equal(session.totalSamples, expectedBefore, 'the partial line at the cut is not read');
      // Plug back in: same path, a new tty; the link reopens it by itself.
      pty = await startPtyPair(device, port);
      await waitFor(() => link.connections === 2 && link.capture !== null, 'the link to reopen the port');
      assert.match(sttyOf(port), /speed 115200 baud/, 'the settings are applied again on reconnect');
      const w2 = await writePaced(device, enc(text.slice(resume)), { bytesPerSecond: 11520 });
      assert.ok(w2.bytes === text.length - resume);
      await waitFor(() => session.totalSamples >= total, `all ${total} complete lines (have ${session.totalSamples})`);
      await new Promise((r) => setTimeout(r, 200));
      assert.equal(session.totalSamples, total);
      const r = await link.stop();
      assert.equal(r.reason, 'closed');
      assert.equal(r.connections, 2);
      assert.equal(r.samples, total);
    } finally {
      await link.stop();
      await pty.stop();
    }
    assert.deepEqual(events, [['disconnect', 'error', expectedBefore], ['open', 2]]);
    assert.deepEqual(session.sourceFormat, { header: ['azimuth_deg', 'x', 'y'], delimiter: ',' });
    // Every sample, bit for bit, in its azimuth.
    assert.deepEqual(session.azimuthsDeg, sim.sets.map((s) => s.azimuthDeg));
    for (const want of expected) {
      const got = session.samples(want.azimuthDeg);
      assert.deepEqual(Array.from(got.x), want.x, `x at ${want.azimuthDeg}`);
      assert.deepEqual(Array.from(got.y), want.y, `y at ${want.azimuthDeg}`);
    }
    const cal = session.calibrate();
    const ref = m.calibrate(expected.map((s) => ({ azimuthDeg: s.azimuthDeg, x: Float64Array.from(s.x), y: Float64Array.from(s.y) })));
    assert.deepEqual(cal.K, ref.K);
    assert.deepEqual(cal.b, ref.b);
    // And it is a good calibration of the simulated sensor.
    assert.ok(Math.hypot(cal.b[0] - sim.truth.b[0], cal.b[1] - sim.truth.b[1]) < 20, `b ${cal.b} vs true ${sim.truth.b}`);
    session.close();
  });

test('serialport: the package loads on first use; a missing one gives a clear error', async () => {
  const SerialPort = await loadSerialPort();
  assert.equal(typeof SerialPort, 'function');
  assert.equal(SerialPort.name, 'SerialPort');
  await assert.rejects(loadSerialPort('serialport-not-installed-here'), (e) => {
    assert.equal(e.code, 'INVALID_ARGUMENT');
    assert.match(e.message, /need the 'serialport-not-installed-here' package \(an optional peer dependency of magcal, not installed\): npm install serialport-not-installed-here/);
    return true;
  });
});
