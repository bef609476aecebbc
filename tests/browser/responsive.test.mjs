// The page stays responsive with a large capture: importing,
// calibrating and exporting 8 x 100,000 samples leaves no long main-thread
// task, and a session of 100,000 samples is saved off the main thread and
// restored bit for bit. Run by capture.test.mjs after app.test.mjs.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFile, writeFile, rm } from 'node:fs/promises';
import { tmpdir, loadavg, cpus } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { launch, sessionInfo, importFile, frames, writeBigCsv, mainThread, TASK_CATEGORIES } from './helpers.mjs';

// The package the Node side uses, as in app.test.mjs (MAGCAL_JS: another copy of js/).
const js = process.env.MAGCAL_JS ? pathToFileURL(`${process.env.MAGCAL_JS}/`).href : new URL('../../js/', import.meta.url).href;
const { createMagcal } = await import(new URL('src/index.node.js', js));
const m = await createMagcal({ simulator: 'atStart' });

let env;
before(async () => {
  env = await launch();
});
after(async () => {
  await env?.close();
});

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
const LONGTASK_MS = Number(process.env.MAGCAL_LONGTASK_MS ?? 100);

/** Observes long tasks from now on (PerformanceObserver); `taken()` returns and forgets those seen so far. */
async function observeLongTasks(page) {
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
 */
async function tracedLongTasks(page, taken, steps) {
  const tracePath = join(tmpdir(), `magcal-longtasks-${process.pid}.json`);
  await taken();
  await env.browser.startTracing(page, { path: tracePath, categories: TASK_CATEGORIES });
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
    await env.browser.stopTracing();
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

test('never frozen: importing, calibrating and exporting 8 x 100,000 samples leaves no long main-thread task', { timeout: 170_000 }, async () => {
  const path = join(tmpdir(), 'big.csv');
  const bytes = await writeBigCsv(m, path);
  const { page, context, errors } = await env.open();
  try {
    const taken = await observeLongTasks(page);
    // Cancel: the first attempt is stopped while the worker parses; nothing is added.
    await page.setInputFiles('#import', path);
    await page.click('#import-confirm');
    await page.click('#import-stop');
    await page.waitForFunction(() => /cancelled/.test(document.querySelector('#source-status').textContent));
    assert.match(await page.textContent('#source-status'), /Import of big\.csv cancelled: nothing was added/);
    assert.equal((await sessionInfo(page)).total, 0);
    const r = await tracedLongTasks(page, taken, async (phase) => {
      const status = await importFile(page, 'big.csv', { path });
      assert.match(status, /Imported 800,?000 samples from big\.csv/);
      await phase(`${(bytes / 1048576).toFixed(1)} MB import`);
      await page.keyboard.press('c');
      await page.waitForSelector('#cal-values', { timeout: 60_000 });
      await frames(page);
      await phase('calibration');
      // Export session: 25 M characters, written in the session worker.
      const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 60_000 }), page.click('#export-session')]);
      await phase('session export');
      const exported = await readFile(await dl.path(), 'utf8');
      assert.equal(JSON.parse(exported).totalSamples, 800_000);
    });
    console.log(`# long tasks (${r.summary})`);
    assert.deepEqual(r.failures, [], `tasks of ${LONGTASK_MS} ms or more`);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('a session of 100,000 samples is saved off the main thread and restores bit for bit', { timeout: 120_000 }, async () => {
  const one = m.simulate({ seed: 7, samplesPerTurn: 100_000, turnsPerAzimuth: 1 }).sets[0];
  const path = join(tmpdir(), 'one-azimuth.csv');
  await writeFile(path, `x,y\n${Array.from(one.x, (x, i) => `${x},${one.y[i]}`).join('\n')}\n`);
  const { page, context, errors } = await env.open();
  try {
    const taken = await observeLongTasks(page);
    const r = await tracedLongTasks(page, taken, async (phase) => {
      await importFile(page, 'one-azimuth.csv', { path });
      await page.waitForFunction(() => /saved in this browser: 100,000 samples/.test(document.querySelector('#save-status').textContent), null, { timeout: 30_000 });
      await phase('import and save of 100,000 samples');
    });
    console.log(`# long tasks (${r.summary})`);
    // Every task but the localStorage write within the limit; the write
    // (3.2 M characters, on the main thread: workers have no localStorage)
    // is printed, the part of the save that is left.
    const writes = await page.evaluate(() => performance.getEntriesByName('save:write', 'measure').map((e) => ({ start: e.startTime, ms: e.duration })));
    const inWrite = (e) => writes.some((w) => w.start >= e.start - 1 && w.start <= e.start + e.ms);
    const tasks = r.phases[0].tasks;
    console.log(`# localStorage write of the 100,000-sample session: ${writes.map((w) => `${Math.round(w.ms)} ms`).join(', ')}; its task: ${tasks.filter(inWrite).map((e) => `${e.ms} ms (CPU ${e.cpu})`).join(', ') || 'under 50 ms'}`);
    assert.deepEqual(tasks.filter((e) => !e.ok && !inWrite(e)), [], `tasks of ${LONGTASK_MS} ms or more besides the storage write`);
    assert.ok(writes.length >= 1, 'the session was written to localStorage');
    // The stored text is the page's own JSON of the session (but for the time it was saved).
    const same = await page.evaluate(() => {
      const strip = (t) => t.replace(/"savedAt":"[^"]*"/, '');
      return strip(localStorage.getItem('magcal.session')) === strip(JSON.stringify(window.magcalApp.session));
    });
    assert.ok(same, 'the worker wrote what JSON.stringify(session) writes');
    const before = await sessionInfo(page);
    await page.reload();
    await page.waitForSelector('#restore', { state: 'visible' });
    await page.click('#restore-yes');
    await page.waitForFunction(() => !document.querySelector('#restore[open]'));
    assert.deepEqual(await sessionInfo(page), before, 'restored bit for bit');
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});
