// Byte sources into a session: Web Serial (a mock port, as the browser
// test uses), a disconnect mid-line and a resume on a new port, Node
// readables (file, TCP), garbage lines, a failing stream.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Readable } from 'node:stream';
import net from 'node:net';
import { writeFile, mkdtemp } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { CaptureSession, openSerialCapture } from '../../src/capture/index.js';
import { captureFromStream } from '../../src/capture/node.js';
import { m, sim, deviceText, chunksOf, bitsEqual } from './fixtures.js';

/** A Web Serial port whose readable delivers `chunks`, then ends or fails. */
function mockPort(chunks, { failWith, keepOpen } = {}) {
  const port = {
    opened: null, closed: 0, readable: null,
    async open(o) {
      if (port.readable) throw new DOMException('already open', 'InvalidStateError');
      port.opened = o;
      let i = 0;
      port.readable = new ReadableStream({
        async pull(c) {
          await new Promise((r) => setTimeout(r, 0));
          if (i < chunks.length) c.enqueue(chunks[i++]);
          else if (failWith) {
            port.readable = null;
            c.error(failWith);
          } else if (!keepOpen) c.close();
        },
      });
    },
    async close() {
      port.closed++;
      port.readable = null;
    },
  };
  return port;
}

const enc = (t) => new TextEncoder().encode(t);

test('serial: a disconnect mid-line keeps the samples, a new port resumes with the learnt header', async () => {
  const sets = sim.sets.slice(0, 2);
  const text = deviceText(sets, { garbageEvery: 50 });
  const cut = text.indexOf('\n', Math.floor(text.length * 0.6)) + 9; // inside a line of the second set
  const resume = text.indexOf('\n', cut + 300) - 6; // inside a later line
  const session = new CaptureSession(m, { azimuthsDeg: [0, 45] });
  const errors = [];
  const p1 = mockPort(chunksOf(enc(text.slice(0, cut))), { failWith: new DOMException('The device has been lost.', 'NetworkError') });
  const c1 = await openSerialCapture(p1, { session, baudRate: 230400 });
  c1.addEventListener('error', (e) => errors.push(e.detail.error));
  // A person moves on to the next azimuth when the first turn is in.
  await new Promise((resolve) => session.addEventListener('turn', resolve, { once: true }));
  const kept = session.samples(0).x.length;
  assert.ok(kept >= 300, `${kept} samples at 0° when its turn completed`);
  session.nextAzimuth();
  await new Promise((r) => setTimeout(r, 5));
  const r1 = await c1.done;
  assert.equal(r1.reason, 'error');
  assert.equal(errors.at(-1).name, 'NetworkError');
  assert.deepEqual(p1.opened, { baudRate: 230400 });
  assert.equal(p1.closed, 1);
  assert.deepEqual(session.sourceFormat, { header: ['t', 'x', 'y'], delimiter: ',' });

  const p2 = mockPort(chunksOf(enc(text.slice(resume)), 7));
  const c2 = await openSerialCapture(p2, { session, baudRate: 230400 });
  const r2 = await c2.done;
  assert.equal(r2.reason, 'closed');
  // Expected: every complete line before the cut, and every complete line after the resume.
  const lines = (s) => s.split('\n').filter((l) => /^[\d.]+,/.test(l));
  const before = lines(text.slice(0, text.lastIndexOf('\n', cut)));
  const after = lines(text.slice(text.indexOf('\n', resume) + 1));
  const all = [...before, ...after].map((l) => l.split(',').map(Number));
  const got = [0, 45].flatMap((a) => { const s = session.samples(a); return Array.from(s.x, (x, i) => [s.t[i], x, s.y[i]]); });
  assert.equal(got.length, all.length);
  assert.deepEqual(got, all);
  session.close();
});

test('serial: close() stops reading cleanly', async () => {
  const session = new CaptureSession(m);
  const chunks = chunksOf(enc(deviceText(sim.sets.slice(0, 1))));
  const port = mockPort(chunks, { keepOpen: true });
  const c = await openSerialCapture(port, { session });
  // Close while reading: once the first lines are in (a fixed pause is too
  // short on a loaded machine), with the port still open.
  for (let waited = 0; session.totalSamples === 0 && waited < 10_000; waited += 10) await new Promise((r) => setTimeout(r, 10));
  const r = await c.close();
  assert.equal(r.reason, 'closed');
  assert.equal(port.closed, 1);
  assert.ok(session.totalSamples > 0);
  await assert.rejects(openSerialCapture({}, { session }), /SerialPort/);
  session.close();
});

test('Node readable: file and TCP socket, garbage lines rejected and counted, last line flushed', async () => {
  const text = deviceText(sim.sets, { garbageEvery: 39 }) + '\u0000\u00ff\u00fe bin\n' + '79.99,1,2';
  const dir = await mkdtemp(join(tmpdir(), 'magcal-cap-'));
  await writeFile(join(dir, 'cap.csv'), text);
  const { createReadStream } = await import('node:fs');

  const fromFile = new CaptureSession(m);
  // A recording has no azimuth column: a rig sets azimuths itself; here all go to 0.
  const r = await captureFromStream(createReadStream(join(dir, 'cap.csv'), { highWaterMark: 333 }), fromFile).done;
  assert.equal(r.reason, 'end');
  assert.equal(r.samples, 2881);
  assert.equal(r.rejected, 8 * 5 + 1, 'ERR lines and the binary line; # comments are not rejects');
  assert.deepEqual(Array.from(fromFile.samples(0).x.slice(-1)), [1]);

  const server = net.createServer((sock) => {
    for (const c of chunksOf(enc(text), 3)) sock.write(c);
    sock.end();
  });
  await new Promise((res) => server.listen(0, '127.0.0.1', res));
  const sock = net.connect(server.address().port, '127.0.0.1');
  const fromTcp = new CaptureSession(m);
  const rt = await captureFromStream(sock, fromTcp).done;
  server.close();
  assert.equal(rt.samples, 2881);
  assert.equal(fromTcp.checksum(), fromFile.checksum());
  fromFile.close(), fromTcp.close();
});

test('Node readable: a stream that fails keeps its complete lines and drops the cut one', async () => {
  const text = deviceText(sim.sets.slice(0, 1));
  async function* failing() {
    yield text.slice(0, 1000);
    yield text.slice(1000, 2000);
    throw new Error('ECONNRESET');
  }
  const s = new CaptureSession(m);
  const c = captureFromStream(failing(), s);
  const errs = [];
  c.addEventListener('error', (e) => errs.push(e.detail.error.message));
  const r = await c.done;
  assert.equal(r.reason, 'error');
  assert.deepEqual(errs, ['ECONNRESET']);
  const complete = text.slice(0, 2000).split('\n').slice(1, -1);
  assert.equal(s.totalSamples, complete.length);
  assert.ok(bitsEqual(s.samples(0).x, sim.sets[0].x.subarray(0, complete.length)));
  s.close();
});

test('a parser given a stream with an azimuth column files samples under it', async () => {
  const lines = ['azimuth_deg,x,y'];
  for (const set of sim.sets) for (let i = 0; i < set.x.length; i++) lines.push(`${set.azimuthDeg},${set.x[i]},${set.y[i]}`);
  const s = new CaptureSession(m);
  await captureFromStream(Readable.from([lines.join('\n')]), s).done;
  const cal = s.calibrate();
  const want = m.calibrate(sim.sets.map((x) => ({ azimuthDeg: x.azimuthDeg, x: x.x, y: x.y })));
  assert.deepEqual(cal.K, want.K);
  assert.deepEqual(cal.b, want.b);
  s.close();
});
