// A real device behind the mock serial port (mock-serial.js's relay): the
// reference C receiver of examples/firmware (test_fw_receiver_double, or
// its version-1 build) runs as a child process reading the bytes the page
// writes on stdin (`--pipe`) and answering on stdout; each reply chunk is
// delivered onto the page's open port, in order.
import { spawn } from 'node:child_process';

/**
 * Exposes window.__serialRelayWrite on `page` (it survives reloads);
 * attach(exe) puts a fresh receiver behind the port (the previous one
 * stopped), detach() stops it and gives the port back to the simulated device.
 * @param {import('playwright-core').Page} page
 */
export async function relayDevice(page) {
  /** @type {import('node:child_process').ChildProcess | null} */
  let proc = null;
  let queue = Promise.resolve();
  const stderr = [];
  await page.exposeFunction('__serialRelayWrite', (bytes) => new Promise((resolve, reject) => {
    if (!proc?.stdin?.writable) return reject(new Error('relay: no receiver attached'));
    proc.stdin.write(Buffer.from(bytes), (e) => (e ? reject(e) : resolve(undefined)));
  }));
  const relay = {
    stderr,
    async attach(exe) {
      await relay.detach();
      const p = spawn(exe, ['--pipe'], { stdio: ['pipe', 'pipe', 'pipe'] });
      proc = p;
      p.stderr.on('data', (d) => stderr.push(String(d)));
      p.stdout.on('data', (d) => {
        const bytes = Array.from(d);
        queue = queue.then(() => page.evaluate((b) => window.__serialMock.deliver(b), bytes)).catch(() => {});
      });
      await page.evaluate(() => { window.__serialMock.relay = true; });
    },
    async detach() {
      const p = proc;
      proc = null;
      await queue;
      if (p && p.exitCode === null && p.signalCode === null) {
        const gone = new Promise((r) => p.once('exit', r));
        p.stdin.end();
        p.kill('SIGTERM');
        await gone;
      }
      await page.evaluate(() => { window.__serialMock.relay = false; }).catch(() => {});
    },
  };
  return relay;
}
