// A real pseudo-terminal pair (Debian's socat) for the serial port tests:
// the "device" end is written like a sensor's UART would be, the "port"
// end is what the code under test opens. Writes are paced at a baud rate.
import { spawn, spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { open } from 'node:fs/promises';
import { constants } from 'node:fs';

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** The skip reason for tests that need socat, or false when it is installed. */
export function socatMissing() {
  const r = spawnSync('socat', ['-V'], { encoding: 'utf8' });
  return r.error || r.status !== 0 ? 'socat is not installed (apt-get install socat, or bash scripts/setup.sh --full)' : false;
}

/** Waits until `pred()` is true (polling), or throws `what` after `ms`. */
export async function waitFor(pred, what, ms = 20_000) {
  const end = Date.now() + ms;
  while (!(await pred())) {
    if (Date.now() > end) throw new Error(`timed out after ${ms} ms waiting for ${what}`);
    await sleep(20);
  }
}

/**
 * Starts `socat pty,raw,echo=0,link=DEVICE pty,raw,echo=0,link=PORT` and
 * resolves once both links exist. stop() kills socat: the port end then
 * sees its device vanish, as when a USB adapter is unplugged.
 */
export async function startPtyPair(device, port) {
  const proc = spawn('socat', ['-d', '-d', `pty,raw,echo=0,link=${device}`, `pty,raw,echo=0,link=${port}`], { stdio: ['ignore', 'ignore', 'pipe'] });
  let log = '';
  proc.stderr.on('data', (d) => (log += d));
  let exited = false;
  proc.on('exit', () => (exited = true));
  await waitFor(() => exited || (existsSync(device) && existsSync(port) && (log.match(/PTY is/g) || []).length >= 2), 'socat to create the pty pair', 10_000);
  if (exited) throw new Error(`socat exited: ${log}`);
  return {
    device, port, proc,
    get log() { return log; },
    async stop() {
      if (exited) return;
      proc.kill('SIGTERM');
      await waitFor(() => exited, 'socat to exit', 5000);
      await waitFor(() => !existsSync(port), 'socat to remove its links', 5000);
    },
  };
}

/**
 * Writes `bytes` to a tty at `bytesPerSecond` (115200 baud 8N1 = 11520 B/s),
 * in irregular chunks every ~10 ms that split lines anywhere, then closes it.
 * @param {string} path @param {Uint8Array} bytes
 * @param {{bytesPerSecond?: number, signal?: AbortSignal}} [o]
 */
export async function writePaced(path, bytes, o = {}) {
  const rate = o.bytesPerSecond ?? 11520;
  const fh = await open(path, constants.O_WRONLY | constants.O_NOCTTY);
  const t0 = performance.now();
  let sent = 0;
  let s = 7;
  try {
    while (sent < bytes.length && !o.signal?.aborted) {
      const due = Math.min(bytes.length, Math.floor(((performance.now() - t0) / 1000) * rate));
      // Irregular pieces (LCG), never more than what is due.
      s = (s * 1103515245 + 12345) % 2147483648;
      const piece = Math.min(due - sent, 16 + (s % 200));
      if (piece > 0) {
        await fh.write(bytes.subarray(sent, sent + piece));
        sent += piece;
      }
      if (sent < due) continue;
      await sleep(10);
    }
  } finally {
    await fh.close();
  }
  return { bytes: sent, seconds: (performance.now() - t0) / 1000 };
}

/** `stty -a` of a tty (its line settings as the kernel holds them). */
export function sttyOf(path) {
  const r = spawnSync('stty', ['-F', path, '-a'], { encoding: 'utf8' });
  if (r.status !== 0) throw new Error(`stty -F ${path}: ${r.stderr}`);
  return r.stdout;
}
