// Shared set-up of the browser tests: the static server, Debian's Chromium
// through playwright-core, a page with console errors collected, and the
// steps a person takes (import a file and confirm its preview).
// MAGCAL_APP_ROOT serves another tree (e.g. the previous page, to check
// that a test fails there); MAGCAL_OUT moves the screenshots.
import { mkdir, writeFile, readFile, rm } from 'node:fs/promises';
import { tmpdir, loadavg, cpus } from 'node:os';
import { join } from 'node:path';
import assert from 'node:assert/strict';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { startServer } from '../../examples/browser/serve.mjs';
import { CHROMIUM_FLAGS } from '../../js/test/helpers/static-server.js';

export const here = (p) => fileURLToPath(new URL(p, import.meta.url));
export const OUT = process.env.MAGCAL_OUT ?? here('./out/');

/** One server and one browser for a test file. */
export async function launch() {
  await mkdir(OUT, { recursive: true });
  const server = await startServer({ root: process.env.MAGCAL_APP_ROOT ?? here('../..'), port: 0 });
  const browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', args: CHROMIUM_FLAGS });
  return {
    server, browser,
    /** A fresh profile (empty localStorage) with the mock serial port and the page loaded. */
    async open({ width = 1366, height = 900, query = '', scale = 1 } = {}) {
      const context = await browser.newContext({ viewport: { width, height }, deviceScaleFactor: scale, acceptDownloads: true });
      await context.addInitScript({ path: here('./mock-serial.js') });
      const page = await context.newPage();
      const errors = [];
      page.on('console', (msg) => msg.type() === 'error' && errors.push(`console: ${msg.text()}`));
      page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
      await page.goto(`${server.url}/examples/browser/${query}`);
      await page.waitForSelector('body[data-ready="true"]');
      return { context, page, errors };
    },
    async close() {
      await browser.close();
      await server.close();
    },
  };
}

/** The page's session summary. */
export const sessionInfo = (page) => page.evaluate(() => {
  const s = window.magcalApp.session;
  return { total: s.totalSamples, sum: s.checksum(), azimuths: [...s.azimuthsDeg], current: s.currentAzimuthDeg };
});

/** Copies of an azimuth's samples. */
export const samplesAt = (page, az) => page.evaluate((a) => {
  const s = window.magcalApp.session.samples(a);
  return { x: [...s.x], y: [...s.y] };
}, az);

/**
 * Imports a file as a person does: picks it, and confirms the preview when
 * the page shows one (the previous page imported without asking, so a test
 * also runs there and fails on what it checks, not on a missing dialog).
 * Resolves when the status line names the file.
 */
export async function importFile(page, name, text, { confirm = true, mode = 'append', before } = {}) {
  // A file on disk is read by the browser itself (a large buffer would be
  // built inside the page by the test driver, one long task of its own).
  if (text?.path) await page.setInputFiles('#import', text.path);
  else await page.setInputFiles('#import', { name, mimeType: 'text/csv', buffer: Buffer.isBuffer(text) ? text : Buffer.from(text) });
  const dialog = await page.waitForSelector('#import-dialog[open]', { timeout: 10_000 }).catch(() => null);
  if (dialog) {
    if (before) await before();
    if (!confirm) return;
    if (mode === 'replace') await page.check('#import-mode-replace');
    await page.click('#import-confirm');
  }
  await page.waitForFunction((n) => document.querySelector('#source-status').textContent.includes(n)
    && !document.querySelector('#import-run:not([hidden])'), name, { timeout: 60_000 });
  return page.textContent('#source-status');
}

/** Waits for the page to have rendered: its redraw, then the figures over two more animation frames. */
export const frames = (page) => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => requestAnimationFrame(r)))));

/**
 * Writes the never-frozen test's input to `path`: the simulator's 8 azimuths
 * of 100,000 samples each (seed 7) as 'azimuth_deg,x,y' (10.5 MB).
 * @returns {Promise<number>} its size in bytes
 */
export async function writeBigCsv(m, path) {
  const big = m.simulate({ seed: 7, samplesPerTurn: 100_000, turnsPerAzimuth: 1 });
  let text = 'azimuth_deg,x,y\n';
  for (const s of big.sets) {
    const rows = new Array(s.x.length);
    for (let i = 0; i < s.x.length; i++) rows[i] = `${s.azimuthDeg},${s.x[i]},${s.y[i]}`;
    text += `${rows.join('\n')}\n`;
  }
  await writeFile(path, text);
  return text.length;
}

/** Trace categories for main-thread tasks with their thread (CPU) time and the page's marks. */
export const TASK_CATEGORIES = ['devtools.timeline', 'toplevel', 'blink.user_timing'];

/**
 * The page's main thread in a Chromium trace (the CrRendererMain with the
 * most events): its events, its top-level tasks of at least `minMs`
 * ({ts, end (µs, trace clock), wallMs, cpuMs}) and the page's
 * performance.mark()s ({name, ts}).
 */
export function mainThread(trace, minMs = 50) {
  const events = trace.traceEvents ?? trace;
  const names = new Map();
  for (const e of events) if (e.ph === 'M' && e.name === 'thread_name') names.set(`${e.pid}:${e.tid}`, e.args.name);
  const byThread = new Map();
  for (const e of events) {
    const k = `${e.pid}:${e.tid}`;
    if (names.get(k) !== 'CrRendererMain') continue;
    if (!byThread.has(k)) byThread.set(k, []);
    byThread.get(k).push(e);
  }
  const [key, own] = [...byThread].sort((a, b) => b[1].length - a[1].length)[0];
  const x = own.filter((e) => e.ph === 'X');
  const runs = x.filter((e) => e.name === 'ThreadControllerImpl::RunTask' || e.name === 'RunTask').sort((a, b) => a.ts - b.ts);
  // Outermost tasks only (a nested run loop runs tasks inside a task).
  const outer = [];
  for (const t of runs) if (!outer.length || t.ts >= outer.at(-1).ts + outer.at(-1).dur) outer.push(t);
  const tasks = outer.filter((t) => t.dur / 1000 >= minMs).map((t) => ({ ts: t.ts, end: t.ts + t.dur, wallMs: t.dur / 1000, cpuMs: (t.tdur ?? t.dur) / 1000 }));
  const marks = own.filter((e) => e.cat?.includes('blink.user_timing')).map((e) => ({ name: e.name, ts: e.ts }));
  return { key, events: x, tasks, marks };
}

/** Irregular chunks (1..61 bytes) of a string or bytes, as plain arrays for page.evaluate. */
export function chunks(str, seed = 5) {
  const bytes = typeof str === 'string' ? new TextEncoder().encode(str) : str;
  const out = [];
  let s = seed;
  for (let i = 0; i < bytes.length;) {
    s = (s * 1103515245 + 12345) % 2147483648;
    const n = 1 + (s % 61);
    out.push(Array.from(bytes.subarray(i, i + n)));
    i += n;
  }
  return out;
}

/** Reloads the page and restores the stored session, once the last save is done. */
export async function reloadAndRestore(page) {
  await page.waitForFunction(() => document.querySelector('#save-status').dataset.ok === 'true');
  await page.waitForTimeout(600);
  await page.reload();
  await page.waitForSelector('#restore', { state: 'visible' });
  await page.click('#restore-yes');
  await page.waitForFunction(() => document.body.dataset.restore === 'restored');
}

// ---- Long main-thread tasks (responsive.test.mjs, session-size.test.mjs) ----

// The issue's limit: no main-thread task of 100 ms or more (MAGCAL_LONGTASK_MS).
// The PerformanceObserver measures wall time, and on a host with more
// runnable threads than cores a task also lasts while its thread waits
// for a core (at load 10-13 on 2 cores a task of 17 ms CPU took 164 ms):
// a trace of the same run gives each task's thread (CPU) time. A task must
// stay under the limit in CPU time always, and in wall time too unless the
// host is oversubscribed (load average above the core count) and the task
// needed less than half the limit of CPU, so that it would end within the
// limit on a core shared with one other thread (printed as 'host'). The
// page before this change had tasks of 57-74 ms CPU, never excused: it failed
// in 4 runs out of 4 at load 9.6-11.1.
export const LONGTASK_MS = Number(process.env.MAGCAL_LONGTASK_MS ?? 100);

/** Observes long tasks from now on (PerformanceObserver); `taken()` returns and forgets those seen so far. */
export async function observeLongTasks(page) {
  await page.evaluate(() => {
    window.__longTasks = [];
    new PerformanceObserver((l) => { for (const e of l.getEntries()) window.__longTasks.push({ start: e.startTime, ms: e.duration }); }).observe({ type: 'longtask' });
  });
  return () => page.evaluate(() => window.__longTasks.splice(0));
}

/**
 * Runs `steps(phase)` traced; each `phase(name)` closes a phase with the long
 * tasks observed since the previous one. Returns, per phase, each task's wall
 * time, the thread (CPU) time of the trace's task at that moment, and
 * whether it is within the limit (see LONGTASK_MS), with a printable summary.
 * `browser`: the one the page is in (its tracing).
 */
export async function tracedLongTasks(browser, page, taken, steps) {
  const tracePath = join(tmpdir(), `magcal-longtasks-${process.pid}.json`);
  await taken();
  await browser.startTracing(page, { path: tracePath, categories: TASK_CATEGORIES });
  const phases = [];
  const load = loadavg()[0];
  try {
    // A mark in both clocks: the page's and the trace's.
    await page.evaluate(() => performance.mark('test:traced'));
    let t = Date.now();
    await steps(async (name) => {
      phases.push({ name, ms: Date.now() - t, tasks: await taken() });
      t = Date.now();
    });
  } finally {
    await browser.stopTracing();
  }
  const pageMark = await page.evaluate(() => performance.getEntriesByName('test:traced').at(-1).startTime);
  const trace = mainThread(JSON.parse(await readFile(tracePath, 'utf8')), 50);
  if (process.env.MAGCAL_TRACE) console.log(JSON.stringify({ trace: trace.tasks, phases }));
  if (!process.env.MAGCAL_KEEP_TRACE) await rm(tracePath, { force: true });
  const ref = trace.marks.find((x) => x.name === 'test:traced');
  assert.ok(ref, 'the trace holds the page\'s mark');
  const offset = ref.ts / 1000 - pageMark;
  const oversubscribed = load > cpus().length;
  // Tasks from before the mark are the start of tracing, not the page's.
  const judged = phases.map((p) => ({ ...p, tasks: p.tasks.filter((e) => e.start >= pageMark).map((e) => {
    const at = e.start + offset;
    const overlap = (x) => Math.min(x.end / 1000, at + e.ms) - Math.max(x.ts / 1000, at);
    const task = trace.tasks.filter((x) => overlap(x) > e.ms / 2).sort((a, b) => overlap(b) - overlap(a))[0];
    const cpu = task ? task.cpuMs : NaN;
    const host = e.ms >= LONGTASK_MS && oversubscribed && cpu < LONGTASK_MS / 2;
    return { start: e.start, ms: Math.round(e.ms), cpu: Math.round(cpu), ok: (e.ms < LONGTASK_MS || host) && !(cpu >= LONGTASK_MS), host };
  }) }));
  const worst = (l, k) => Math.max(0, ...l.map((e) => (Number.isFinite(e[k]) ? e[k] : 0)));
  const list = (l) => l.map((e) => `${e.ms}${Number.isFinite(e.cpu) ? ` (CPU ${e.cpu})` : ''}${e.host ? ' host' : ''}`).join(', ') || 'none';
  const summary = `limit ${LONGTASK_MS} ms; load average ${load.toFixed(1)} on ${cpus().length} cores: ` + judged.map((p) =>
    `${p.name} in ${p.ms} ms: longest ${worst(p.tasks, 'ms')} ms wall, ${worst(p.tasks, 'cpu')} ms CPU [${list(p.tasks)}]`).join('; ');
  const failures = judged.flatMap((p) => (p.tasks.some((e) => !e.ok) ? [`${p.name}: ${list(p.tasks.filter((e) => !e.ok))}`] : []));
  return { phases: judged, summary, failures };
}
