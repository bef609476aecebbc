// A session of 8 x 400,000 samples (issue 33): saved in IndexedDB in the
// binary form (js/app/idb.js) without a main-thread task of 100 ms, through
// a reload bit for bit (count and checksum of every sample), seen by a
// second tab that is told another tab writes it; samples captured after
// the restore are saved as the chunks they were appended to, and are there
// after the tab closes. A session stored in the previous IndexedDB form
// (the magcal.session text) still restores and is written again as binary.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { pathToFileURL } from 'node:url';
import { launch, sessionInfo, observeLongTasks, tracedLongTasks, LONGTASK_MS } from './helpers.mjs';

// The package the Node side uses, as in app.test.mjs (MAGCAL_JS: another copy of js/).
const js = process.env.MAGCAL_JS ? pathToFileURL(`${process.env.MAGCAL_JS}/`).href : new URL('../../js/', import.meta.url).href;
const { createMagcal } = await import(new URL('src/index.node.js', js));
const { CaptureSession } = await import(new URL('src/capture/index.js', js));
const m = await createMagcal();

let env;
before(async () => {
  env = await launch();
});
after(async () => {
  await env?.close();
});

/** Samples per azimuth of the large session. */
const N = 400_000;
const AZ8 = [0, 45, 90, 135, 180, 225, 270, 315];

/**
 * Makes the page's session one of `n` samples at each of the 8 azimuths
 * (a rolled carrier's ellipse, noise in every bit, time stamps at 100 Hz),
 * built in the page from Float64Arrays as a restore builds it (feeding 3.2 M
 * samples through addSamples, each with its live refit, would take minutes
 * on a loaded host), then attached with the page's own useSession: its
 * saver writes it. `caps`: the session's caps (default: the page's).
 */
function feed(page, n, caps = {}) {
  return page.evaluate(async ({ n, azimuths, caps }) => {
    const at = (f) => new URL(f, document.querySelector('script[type=module]').src).href;
    const { useSession } = await import(at('sessions.js'));
    const { saveNow } = await import(at('saving.js'));
    const app = window.magcalApp;
    const Session = app.session.constructor;
    let seed = 12345;
    const noise = () => ((seed = (Math.imul(seed, 1103515245) + 12345) >>> 0) / 2 ** 32 - 0.5);
    const doc = {
      schema: 'magcal.session', version: 1, options: { ...caps, azimuthsDeg: azimuths }, currentAzimuthDeg: azimuths[0],
      azimuths: azimuths.map((a) => {
        const x = new Float64Array(n);
        const y = new Float64Array(n);
        const t = new Float64Array(n);
        const r = (a * Math.PI) / 180;
        for (let i = 0; i < n; i++) {
          const th = (2 * Math.PI * i) / n;
          x[i] = 20 + 310 * Math.cos(th) * Math.cos(r) - 40 * Math.sin(th) + 0.5 * noise();
          y[i] = -15 + 290 * Math.sin(th) + 25 * Math.cos(th) * Math.sin(r) + 0.5 * noise();
          t[i] = 1.7e9 + i * 0.01 + a;
        }
        return { azimuthDeg: a, count: n, selection: 'all', x, y, t };
      }),
    };
    const s = await Session.fromJSONAsync(app.magcal, doc);
    useSession(s);
    saveNow();
  }, { n, azimuths: AZ8, caps });
}

const saveLine = (page) => page.evaluate(() => {
  const el = document.querySelector('#save-status');
  return { text: el.textContent, samples: el.dataset.samples, ok: el.dataset.ok };
});
/** The binary saves' details (samples written, of how many, ms), oldest first. */
const binarySaves = (page) => page.evaluate(() => performance.getEntriesByName('save:binary-done').map((e) => e.detail));
const perAzimuth = (page) => page.evaluate(() => window.magcalApp.session.azimuthsDeg.map((a) => window.magcalApp.session.sets.get(a).count));

test('8 x 400,000 samples: saved in IndexedDB (binary) and restored after a reload bit for bit, no task of 100 ms; a second tab is told; samples added later survive the tab closing', { timeout: 900_000 }, async () => {
  const { page, context, errors } = await env.open();
  try {
    const url = page.url();
    const taken = await observeLongTasks(page);
    await feed(page, N);
    assert.equal(await page.evaluate(() => window.magcalApp.session.totalSamples), 8 * N);
    const want = await sessionInfo(page);
    const saving = await tracedLongTasks(env.browser, page, taken, async (phase) => {
      await page.waitForFunction((n) => document.querySelector('#save-status').dataset.samples === String(n), 8 * N, { timeout: 300_000 });
      await phase('save of 8 x 400,000 samples');
    });
    console.log(`# long tasks (${saving.summary})`);
    const line = await saveLine(page);
    assert.equal(line.ok, 'true', line.text);
    assert.match(line.text, /^Session saved in this browser: 3,200,000 samples \(75000 KiB, IndexedDB\)/);
    const saves = await binarySaves(page);
    const full = saves[0];
    if (process.env.MAGCAL_DEBUG) console.log(JSON.stringify(saves));
    assert.deepEqual([full.written, full.total], [8 * N, 8 * N], 'the first save writes every sample');
    // Any later one (a change of the document only) writes no samples.
    assert.deepEqual(saves.slice(1).map((d) => d.written).filter((w) => w > 0), []);
    // The record: the document without samples, its chunks Float64Arrays.
    const rec = await page.evaluate(() => new Promise((resolve, reject) => {
      const r = indexedDB.open('magcal', 1);
      r.onerror = () => reject(r.error);
      r.onsuccess = () => {
        const st = r.result.transaction('sessions').objectStore('sessions');
        const doc = st.get('magcal.session');
        const chunk = st.get(['chunk', 90, 3]);
        const keys = st.getAllKeys(IDBKeyRange.bound(['chunk'], ['chunk', []]));
        keys.onsuccess = () => {
          r.result.close();
          resolve({ schema: doc.result.schema, counts: doc.result.azimuths.map((a) => a.count), hasText: 'x' in doc.result.azimuths[0],
            chunk: Object.prototype.toString.call(chunk.result.x), chunkLength: chunk.result.x.length, chunks: keys.result.length });
        };
      };
    }));
    assert.deepEqual(rec, { schema: 'magcal.session.binary', counts: Array(8).fill(N), hasText: false, chunk: '[object Float64Array]', chunkLength: 16384, chunks: 8 * Math.ceil(N / 16384) });
    assert.deepEqual(saving.failures, [], `tasks of ${LONGTASK_MS} ms or more while saving`);

    // Reload: the offer, then the restore, traced.
    await page.reload();
    await page.waitForSelector('#restore', { state: 'visible' });
    assert.match(await page.textContent('#restore-text'), /holds 3200000 samples at 8 azimuths/);
    const taken2 = await observeLongTasks(page);
    const restoring = await tracedLongTasks(env.browser, page, taken2, async (phase) => {
      await page.click('#restore-yes');
      await page.waitForFunction(() => document.body.dataset.restore === 'restored', null, { timeout: 300_000 });
      await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => setTimeout(r, 500)))));
      await phase('restore of 8 x 400,000 samples');
    });
    console.log(`# long tasks (${restoring.summary})`);
    if (process.env.MAGCAL_DEBUG) {
      console.log(JSON.stringify(await page.evaluate(() => performance.getEntriesByType('measure').map((e) => [e.name, Math.round(e.startTime), Math.round(e.duration)]))));
      console.log(JSON.stringify(restoring.phases[0].tasks.map((e) => [Math.round(e.start), e.ms, e.cpu])));
    }
    const times = await page.evaluate(() => ['restore:read', 'restore:build', 'restore:coverage'].map((n) => Math.round(performance.getEntriesByName(n, 'measure').at(-1)?.duration)));
    console.log(`# 8 x 400,000 samples: save ${Math.round(full.ms)} ms (first copy to commit); restore: read ${times[0]} ms, build ${times[1]} ms, coverage in the worker ${times[2]} ms`);
    assert.deepEqual(await perAzimuth(page), Array(8).fill(N), 'exact counts');
    assert.deepEqual(await sessionInfo(page), want, 'restored bit for bit (checksum of every sample)');
    assert.deepEqual(restoring.failures, [], `tasks of ${LONGTASK_MS} ms or more while restoring`);

    // A second tab sees the stored session and is told another tab writes it.
    const b = await context.newPage();
    b.on('pageerror', (e) => errors.push(`pageerror b: ${e.message}`));
    await b.goto(url);
    await b.waitForSelector('body[data-ready="true"]');
    assert.equal(await b.isVisible('#restore'), false, 'no restore offer in the tab that does not write');
    const other = await b.evaluate(() => ({ text: document.querySelector('#save-status').textContent, stored: document.querySelector('#save-status').dataset.storedSamples }));
    assert.match(other.text, /^Another tab of this page is saving its session in this browser: this tab's samples are NOT saved here\..* It keeps 3,200,000 samples at 8 azimuths, last saved at /);
    assert.equal(other.stored, String(8 * N));
    assert.equal(await b.isVisible('#save-takeover'), true);
    await b.close();

    // Samples captured after the restore (100 Hz at 45°, in batches as a port delivers them): each save writes the chunk they were appended to.
    await page.evaluate(async () => {
      const s = window.magcalApp.session;
      s.setAzimuth(45);
      for (let k = 0; k < 20; k++) {
        const x = Float64Array.from({ length: 100 }, (_, i) => 300 * Math.cos(i / 16 + k) + 1e-9 * k);
        const y = Float64Array.from({ length: 100 }, (_, i) => 280 * Math.sin(i / 16 + k));
        s.addSamples({ x, y, t: Float64Array.from({ length: 100 }, (_, i) => 1.8e9 + k + i / 100) });
        await new Promise((r) => setTimeout(r, 100));
      }
    });
    await page.waitForFunction((n) => document.querySelector('#save-status').dataset.samples === String(n), 8 * N + 2000, { timeout: 60_000 });
    const during = await binarySaves(page);
    const small = during.at(-1);
    console.log(`# saves during capture after the restore: ${during.map((d) => `${d.written} samples written of ${d.total} in ${Math.round(d.ms)} ms`).join('; ')}`);
    assert.equal(small.total, 8 * N + 2000);
    assert.ok(during.every((d) => d.written <= 2 * 16384), 'each writes only the chunks samples were appended to');
    const grown = await sessionInfo(page);
    // Closed: the next tab restores the samples added.
    await page.close();
    const c = await context.newPage();
    c.on('pageerror', (e) => errors.push(`pageerror c: ${e.message}`));
    await c.goto(url);
    await c.waitForSelector('#restore', { state: 'visible' });
    await c.click('#restore-yes');
    await c.waitForFunction(() => document.body.dataset.restore === 'restored', null, { timeout: 300_000 });
    assert.deepEqual(await sessionInfo(c), grown, 'the samples added after the restore are there, bit for bit');
    assert.deepEqual(await perAzimuth(c), AZ8.map((a) => (a === 45 ? N + 2000 : N)));
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('a session stored in the previous IndexedDB form (text) restores, with the old caps raised, and is written again as binary', { timeout: 300_000 }, async () => {
  const { page, context, errors } = await env.open();
  try {
    // 8 x 25,000 samples with the old caps, stored as the page before the binary form stored it.
    await feed(page, 25_000, { maxSamplesPerAzimuth: 200_000, maxTotalSamples: 1_000_000 });
    await page.waitForFunction(() => document.querySelector('#save-status').dataset.samples === '200000', null, { timeout: 120_000 });
    const want = await sessionInfo(page);
    await page.evaluate(async () => {
      const { stopSaver } = await import(new URL('saving.js', document.querySelector('script[type=module]').src).href);
      stopSaver();
      const s = window.magcalApp.session;
      const text = JSON.stringify(s);
      const marker = JSON.stringify({ schema: 'magcal.session.marker', in: 'indexeddb', savedAt: new Date().toISOString(), totalSamples: s.totalSamples,
        azimuths: s.azimuthsDeg.map((a) => ({ azimuthDeg: a, count: s.sets.get(a).count })), chars: text.length });
      await new Promise((resolve, reject) => {
        const r = indexedDB.open('magcal', 1);
        r.onerror = () => reject(r.error);
        r.onsuccess = () => {
          const tx = r.result.transaction('sessions', 'readwrite');
          tx.objectStore('sessions').clear();
          tx.objectStore('sessions').put(text, 'magcal.session');
          tx.oncomplete = () => { r.result.close(); resolve(); };
          tx.onerror = () => reject(tx.error);
        };
      });
      localStorage.setItem('magcal.session', marker);
    });
    await page.reload();
    await page.waitForSelector('#restore', { state: 'visible' });
    await page.click('#restore-yes');
    await page.waitForFunction(() => document.body.dataset.restore === 'restored', null, { timeout: 120_000 });
    assert.deepEqual(await sessionInfo(page), want, 'the text form restores bit for bit');
    assert.deepEqual(await page.evaluate(() => [window.magcalApp.session.options.maxSamplesPerAzimuth, window.magcalApp.session.options.maxTotalSamples]), [500_000, 4_000_000], 'the old default caps are today\'s');
    // Written again at once, as binary.
    await page.waitForFunction(() => performance.getEntriesByName('save:binary-done').length > 0, null, { timeout: 120_000 });
    const schema = await page.evaluate(() => new Promise((resolve, reject) => {
      const r = indexedDB.open('magcal', 1);
      r.onerror = () => reject(r.error);
      r.onsuccess = () => {
        const g = r.result.transaction('sessions').objectStore('sessions').get('magcal.session');
        g.onsuccess = () => { r.result.close(); resolve(typeof g.result === 'string' ? 'text' : g.result?.schema); };
      };
    }));
    assert.equal(schema, 'magcal.session.binary');
    await page.reload();
    await page.waitForSelector('#restore', { state: 'visible' });
    await page.click('#restore-yes');
    await page.waitForFunction(() => document.body.dataset.restore === 'restored', null, { timeout: 120_000 });
    assert.deepEqual(await sessionInfo(page), want, 'and the binary form restores bit for bit');
    // Keep both: the binary form downloaded as a magcal.session file, the same samples.
    await page.reload();
    await page.waitForSelector('#restore', { state: 'visible' });
    const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 120_000 }), page.click('#restore-both')]);
    const file = CaptureSession.fromJSON(m, await readFile(await dl.path(), 'utf8'));
    assert.deepEqual([file.totalSamples, file.checksum()], [want.total, want.sum], 'the downloaded file holds the stored samples bit for bit');
    file.close();
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});
