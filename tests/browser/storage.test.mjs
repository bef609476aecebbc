// The stored session (issue 33): Discard deletes the samples kept in
// IndexedDB, not only their summary in localStorage; a change is saved when
// the tab hides and when it closes at once.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { writeFile, rm } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join, basename } from 'node:path';
import { launch, here, importFile, sessionInfo } from './helpers.mjs';
import { m } from './live-helpers.mjs';

let env;
before(async () => {
  env = await launch();
});
after(async () => {
  await env?.close();
});

/** The IndexedDB record of the stored session (its size: characters of the text form, bytes of samples of the binary form), or null. */
const idbRecord = (page) => page.evaluate(() => new Promise((resolve, reject) => {
  const r = indexedDB.open('magcal', 1);
  r.onupgradeneeded = () => r.result.createObjectStore('sessions');
  r.onerror = () => reject(r.error);
  r.onsuccess = () => {
    const get = r.result.transaction('sessions').objectStore('sessions').get('magcal.session');
    get.onsuccess = () => { r.result.close(); resolve(typeof get.result === 'string' ? get.result.length : get.result?.bytes ?? get.result ?? null); };
    get.onerror = () => reject(get.error);
  };
}));

/** A page of the same profile (localStorage and IndexedDB), ready. */
async function reopen(context, url) {
  const page = await context.newPage();
  await page.goto(url);
  await page.waitForSelector('body[data-ready="true"]');
  return page;
}

async function bigCsv(perAzimuth) {
  const big = m.simulate({ seed: 4, samplesPerTurn: perAzimuth, turnsPerAzimuth: 1 });
  const path = join(tmpdir(), `magcal-storage-${process.pid}-${perAzimuth}.csv`);
  await writeFile(path, `azimuth_deg,x,y\n${big.sets.map((s) => Array.from(s.x, (x, i) => `${s.azimuthDeg},${x},${s.y[i]}`).join('\n')).join('\n')}\n`);
  return path;
}

test('Discard deletes the session kept in IndexedDB (record and summary); a later small session leaves no IndexedDB copy', { timeout: 180_000 }, async () => {
  const path = await bigCsv(25_000);
  const { page, context, errors } = await env.open();
  try {
    await importFile(page, basename(path), { path });
    await page.waitForFunction(() => document.querySelector('#save-status').dataset.samples === '200000', null, { timeout: 90_000 });
    assert.match(await page.textContent('#save-status'), /IndexedDB/);
    assert.ok((await idbRecord(page)) > 4_500_000, 'the document is in IndexedDB');
    const url = page.url();
    await page.close();
    const again = await reopen(context, url);
    await again.waitForSelector('#restore', { state: 'visible' });
    await again.click('#restore-no');
    await again.waitForFunction(() => document.body.dataset.restore === 'discarded');
    assert.equal(await idbRecord(again), null, 'no IndexedDB record of the discarded session');
    assert.equal(await again.evaluate(() => localStorage.getItem('magcal.session')), null, 'no summary either');
    assert.equal(await again.textContent('#action-status'), 'The saved capture was discarded.');
    // A session in IndexedDB, then a small one saved in localStorage: the large copy goes.
    await importFile(again, basename(path), { path });
    await again.waitForFunction(() => document.querySelector('#save-status').dataset.samples === '200000', null, { timeout: 90_000 });
    assert.ok((await idbRecord(again)) > 4_500_000);
    await again.click('#new-session');
    await importFile(again, 'capture.csv', { path: here('../../examples/data/capture.csv') });
    await again.waitForFunction(() => document.querySelector('#save-status').dataset.samples === '2880');
    await again.waitForFunction(() => new Promise((r) => setTimeout(r, 200)).then(() => true));
    assert.equal(await idbRecord(again), null, 'the IndexedDB copy the marker pointed to is deleted');
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
    await rm(path, { force: true });
  }
});

test('a change saved when the tab closes at once (localStorage) and when it hides (IndexedDB)', { timeout: 180_000 }, async () => {
  const path = await bigCsv(25_000);
  const { page, context, errors } = await env.open();
  try {
    const url = page.url();
    await importFile(page, 'capture.csv', { path: here('../../examples/data/capture.csv') });
    await page.waitForFunction(() => document.querySelector('#save-status').dataset.samples === '2880');
    // The change: the next azimuth, and the page closed in the same breath.
    await page.evaluate(() => window.magcalApp.session.nextAzimuth());
    const changed = await sessionInfo(page);
    assert.equal(changed.current, 45);
    await page.close();
    let p = await reopen(context, url);
    await p.waitForSelector('#restore', { state: 'visible' });
    await p.click('#restore-yes');
    await p.waitForFunction(() => document.body.dataset.restore === 'restored');
    assert.deepEqual(await sessionInfo(p), changed, 'the change made just before closing is there');
    // IndexedDB: a session of 200,000 samples; a change, the tab hidden: written at once.
    await p.click('#new-session');
    await importFile(p, basename(path), { path });
    await p.waitForFunction(() => document.querySelector('#save-status').dataset.samples === '200000', null, { timeout: 90_000 });
    const hidden = await p.evaluate(() => {
      // The save line is cleared first: the next save's line can read the
      // same as the last one (the same size and second).
      document.querySelector('#save-status').textContent = '';
      window.magcalApp.session.nextAzimuth();
      Object.defineProperty(document, 'visibilityState', { value: 'hidden', configurable: true });
      document.dispatchEvent(new Event('visibilitychange'));
      // Written now, not 300 ms later: the save has left the timer.
      return document.querySelector('#save-status').textContent;
    });
    void hidden;
    const want = await sessionInfo(p);
    await p.waitForFunction(() => document.querySelector('#save-status').textContent !== '', null, { timeout: 60_000 });
    await p.close();
    p = await reopen(context, url);
    await p.waitForSelector('#restore', { state: 'visible' });
    await p.click('#restore-yes');
    await p.waitForFunction(() => document.body.dataset.restore === 'restored', null, { timeout: 60_000 });
    assert.deepEqual(await sessionInfo(p), want, 'the change made before the tab hid is there');
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
    await rm(path, { force: true });
  }
});
