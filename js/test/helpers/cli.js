// Runs the Node CLI as a child process and reads its --progress json events.
import { spawn } from 'node:child_process';
import { fileURLToPath } from 'node:url';

export const bin = fileURLToPath(new URL('../../bin/magcal.js', import.meta.url));

/**
 * Starts `magcal ARGS...`; `events` fills with the JSON objects it prints,
 * `waitEvent(pred)` resolves with the first one matching, `exit` with
 * {code, signal, stdout, stderr}.
 */
export function startCli(args, { cwd } = {}) {
  const child = spawn(process.execPath, [bin, ...args], { cwd, stdio: ['pipe', 'pipe', 'pipe'] });
  const events = [];
  const waiters = [];
  let stdout = '', stderr = '', buf = '';
  child.stdout.on('data', (d) => {
    stdout += d;
    buf += d;
    let nl;
    while ((nl = buf.indexOf('\n')) >= 0) {
      const line = buf.slice(0, nl);
      buf = buf.slice(nl + 1);
      let ev;
      try {
        ev = JSON.parse(line);
      } catch {
        continue;
      }
      events.push(ev);
      for (const w of [...waiters]) if (w.pred(ev)) waiters.splice(waiters.indexOf(w), 1), w.resolve(ev);
    }
  });
  child.stderr.on('data', (d) => (stderr += d));
  const exit = new Promise((resolve) => child.on('close', (code, signal) => {
    for (const w of waiters) w.reject(new Error(`the CLI exited (${code}) before the event; stderr: ${stderr}`));
    resolve({ code, signal, stdout, stderr });
  }));
  return {
    child, events, exit,
    waitEvent(pred, ms = 30_000) {
      const hit = events.find(pred);
      if (hit) return Promise.resolve(hit);
      return new Promise((resolve, reject) => {
        const w = { pred, resolve, reject };
        waiters.push(w);
        setTimeout(() => reject(new Error(`no matching event within ${ms} ms; events: ${JSON.stringify(events.slice(-5))}; stderr: ${stderr}`)), ms).unref();
      });
    },
  };
}
