// The page stays responsive with a large capture: importing,
// calibrating and exporting 8 x 100,000 samples leaves no long main-thread
// task, and a session of 100,000 samples is saved off the main thread and
// restored bit for bit. Run by capture.test.mjs after app.test.mjs.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFile, writeFile } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { launch, sessionInfo, importFile, frames, writeBigCsv, observeLongTasks, tracedLongTasks as traced, LONGTASK_MS } from './helpers.mjs';

// The package the Node side uses, as in app.test.mjs (MAGCAL_JS: another copy of js/).
const js = process.env.MAGCAL_JS ? pathToFileURL(`${process.env.MAGCAL_JS}/`).href : new URL('../../js/', import.meta.url).href;
const { createMagcal } = await import(new URL('src/index.node.js', js));
const m = await createMagcal({ simulator: 'atStart' });

let env;
const tracedLongTasks = (page, taken, steps) => traced(env.browser, page, taken, steps);
before(async () => {
  env = await launch();
});
after(async () => {
  await env?.close();
});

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
