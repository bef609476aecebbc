// magcal send against a real pseudo-terminal pair (socat): on the device
// end a small simulated receiver (the rules of examples/firmware, in JS)
// prints sensor lines, acknowledges and reads back; and, when the C
// receiver has been built (MAGCAL_FW_RECEIVER, or build*/tests/
// test_fw_receiver_double), the reference C receiver itself on the pty.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, writeFileSync } from 'node:fs';
import { open } from 'node:fs/promises';
import { constants } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { socatMissing, startPtyPair, waitFor } from './helpers/pty.js';
import { cReceiver } from './helpers/firmware.js';
import { parseLine, frame, encodeSet, encodeGet } from '../src/device/index.js';

const skip = socatMissing();
const bin = fileURLToPath(new URL('../bin/magcal.js', import.meta.url));
const cal = { K: [[1.0123, 0.0042], [0.0042, 0.9876]], b: [120.5, -33.25], azimuthOffset: { m: [1.5, -0.5], n: [0.25, 2] } };

/** Runs the CLI asynchronously (the receiver runs in this process meanwhile). */
function runCli(args) {
  return new Promise((resolve) => {
    const p = spawn(process.execPath, [bin, ...args], { stdio: ['ignore', 'pipe', 'pipe'] });
    let stdout = '', stderr = '';
    p.stdout.on('data', (d) => (stdout += d));
    p.stderr.on('data', (d) => (stderr += d));
    const timer = setTimeout(() => p.kill('SIGKILL'), 20_000);
    p.on('exit', (status) => {
      clearTimeout(timer);
      resolve({ status, stdout, stderr });
    });
  });
}

/** A receiver on the device end of the pty; `mode`: 'ok', 'corrupt' (NAK CRC) or 'silent'. */
async function receiver(path, mode) {
  const fh = await open(path, constants.O_RDWR | constants.O_NOCTTY);
  const got = [];
  let stored = null;
  let stop = false;
  let partial = '';
  const reply = (s) => fh.write(s);
  // The sensor keeps printing samples, so the CLI must skip them.
  await reply('t,x,y\n0.01,120,-30\n');
  const loop = (async () => {
    const buf = Buffer.alloc(512);
    while (!stop) {
      const { bytesRead } = await fh.read(buf, 0, buf.length, null).catch(() => ({ bytesRead: 0 }));
      if (!bytesRead) break;
      got.push(...buf.subarray(0, bytesRead));
      partial += buf.subarray(0, bytesRead).toString('latin1');
      let i;
      while ((i = partial.indexOf('\n')) >= 0) {
        let line = partial.slice(0, i);
        partial = partial.slice(i + 1);
        if (mode === 'silent') continue;
        if (mode === 'corrupt' && line.includes(',SET,')) line = line.replace(',SET,', ',SEt,');
        const p = parseLine(line);
        if (!p.ok) await reply(frame('MAGCAL,1,NAK,CRC'));
        else if (p.verb === 'SET') {
          stored = { id: p.fields[0], crc: line.slice(-8), v: p.fields.slice(1) };
          await reply(`0.02,121,-31\n${frame(`MAGCAL,1,ACK,${stored.id},${stored.crc}`)}`);
        } else if (p.verb === 'GET') await reply(frame(`MAGCAL,1,CAL,${stored.id},${stored.crc},${stored.v.join(',')}`));
      }
    }
  })();
  return { got, async close() { stop = true; await fh.close().catch(() => {}); await loop; } };
}

function setup() {
  const dir = mkdtempSync(join(tmpdir(), 'magcal-send-'));
  const calPath = join(dir, 'cal.json');
  writeFileSync(calPath, JSON.stringify({ schema: 'magcal.calibration', version: 1, K: cal.K, b: cal.b, azimuth_offset: cal.azimuthOffset }));
  return { dir, calPath };
}

test('magcal send over a pty: stored, acknowledged and read back; the bytes are the encoder\'s', { skip, timeout: 60_000 }, async () => {
  const { dir, calPath } = setup();
  const pty = await startPtyPair(join(dir, 'dev'), join(dir, 'port'));
  const rx = await receiver(pty.device, 'ok');
  try {
    const r = await runCli(['send', '--port', pty.port, '--calibration', calPath, '--id', 'board-7', '--baud', '115200']);
    assert.equal(r.status, 0, r.stderr);
    assert.match(r.stdout, /stored on the device as board-7 and read back equal/);
    await waitFor(() => rx.got.length >= encodeSet(cal, { id: 'board-7' }).bytes.length + encodeGet().length, 'the bytes to arrive');
    assert.equal(Buffer.from(rx.got).toString(), encodeSet(cal, { id: 'board-7' }).line + encodeGet());
  } finally {
    // socat first: a read pending on the pty ends with it (closing the file while it waits would hang).
    await pty.stop();
    await rx.close();
  }
});

test('magcal send: a refused packet and a silent device fail with the reason', { skip, timeout: 60_000 }, async () => {
  const { dir, calPath } = setup();
  for (const [mode, want] of [['corrupt', /refused the calibration: NAK CRC, the checksum does not match .*nothing was stored \(CRC\)/], ['silent', /no answer from the device within 300 ms.*\(TIMEOUT\)/]]) {
    const pty = await startPtyPair(join(dir, `dev-${mode}`), join(dir, `port-${mode}`));
    const rx = await receiver(pty.device, mode);
    try {
      const r = await runCli(['send', '--port', pty.port, '--calibration', calPath, '--timeout', '300']);
      assert.equal(r.status, 1, `${mode}: ${r.stdout}`);
      assert.match(r.stderr, want);
    } finally {
      await pty.stop();
      await rx.close();
    }
  }
});

test('magcal send: usage errors and --dry-run', () => {
  const { calPath } = setup();
  const run = (args) => spawnSync(process.execPath, [bin, ...args], { encoding: 'utf8' });
  let r = run(['send', '--calibration', calPath]);
  assert.equal(r.status, 2);
  assert.match(r.stderr, /--port PATH is required/);
  r = run(['send', '--port', '/dev/null', '--calibration', calPath, '--encoding', 'nmea']);
  assert.match(r.stderr, /'nmea' is not magcal or motioncal/);
  r = run(['send', '--port', '/dev/null', '--calibration', calPath, '--id', 'a b']);
  assert.match(r.stderr, /--id: 'a b' is not 1 to 32/);
  r = run(['send', '--calibration', calPath, '--dry-run', '--id', 'x1']);
  assert.equal(r.status, 0, r.stderr);
  assert.equal(r.stdout, encodeSet(cal, { id: 'x1' }).line);
  r = run(['send', '--calibration', calPath, '--dry-run', '--encoding', 'motioncal']);
  assert.equal(r.status, 1);
  assert.match(r.stderr, /no field for the azimuth offset/);
  r = run(['send', '--port', '/nonexistent/tty', '--calibration', calPath]);
  assert.equal(r.status, 1);
  assert.match(r.stderr, /\/nonexistent\/tty: cannot open or write/);
});

test('magcal send to the C reference receiver on a pty (examples/firmware)', { skip: skip || (!cReceiver() && 'the C receiver is not built (ctest -R firmware builds it)'), timeout: 60_000 }, async () => {
  const { dir, calPath } = setup();
  const port = join(dir, 'cport');
  const proc = spawn('socat', [`pty,raw,echo=0,link=${port}`, `EXEC:${cReceiver()} --pipe`], { stdio: 'ignore' });
  try {
    await waitFor(() => existsSync(port), 'socat to create the pty', 10_000);
    const r = await runCli(['send', '--port', port, '--calibration', calPath, '--id', 'c-receiver']);
    assert.equal(r.status, 0, r.stderr);
    assert.match(r.stdout, /stored on the device as c-receiver and read back equal/);
  } finally {
    proc.kill('SIGTERM');
  }
});

test('magcal send with a roll correction: version 2 to the C receiver, version 1 (the correction on the host) to a version-1 one', { skip: skip || ((!cReceiver() || !cReceiver(1)) && 'the C receivers are not built (ctest -R firmware builds them)'), timeout: 90_000 }, async () => {
  const calPath = fileURLToPath(new URL('../../tests/data/verify-cal-corrected.json', import.meta.url));
  const dir = mkdtempSync(join(tmpdir(), 'magcal-send-v2-'));
  for (const protocol of /** @type {const} */ ([2, 1])) {
    const port = join(dir, `port${protocol}`);
    const proc = spawn('socat', [`pty,raw,echo=0,link=${port}`, `EXEC:${cReceiver(protocol)} --pipe`], { stdio: 'ignore' });
    try {
      await waitFor(() => existsSync(port), 'socat to create the pty', 10_000);
      const r = await runCli(['send', '--port', port, '--calibration', calPath, '--timeout', '5000']);
      assert.equal(r.status, 0, r.stderr);
      if (protocol === 2) {
        assert.match(r.stdout, /read back equal \(17 values within float precision\)/);
        assert.doesNotMatch(r.stdout, /version 1/);
      } else {
        assert.match(r.stdout, /read back equal \(11 values within float precision\); the device speaks protocol version 1 only \(NAK VERSION to version 2\).*roll correction \(order 2\).*stays on the host/);
      }
    } finally {
      proc.kill('SIGTERM');
    }
  }
});
