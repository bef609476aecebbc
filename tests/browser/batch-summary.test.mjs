// Export batch summary (js/app/batch-summary.js): the page's session as a
// row of `magcal batch --summary`, the CLI's columns and CSV form, its
// numbers those of calibrateMany() on the same samples in Node; a session
// without a complete turn everywhere is a failed row that says why.
// Run by scripts/test-browser.sh.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { createHash } from 'node:crypto';
import { pathToFileURL } from 'node:url';
import { launch } from './helpers.mjs';

const js = process.env.MAGCAL_JS ? pathToFileURL(`${process.env.MAGCAL_JS}/`).href : new URL('../../js/', import.meta.url).href;
const { createMagcal, SUMMARY_COLUMNS } = await import(new URL('src/index.node.js', js));
const { CaptureSession } = await import(new URL('src/capture/index.js', js));
const m = await createMagcal({ simulator: 'atStart' });
const sim = m.simulate({ seed: 21 });

let env;
before(async () => {
  env = await launch();
});
after(async () => {
  await env?.close();
});

/** A session of the first `n` simulated azimuths (of the default 8). */
function session(n) {
  const s = new CaptureSession(m);
  for (let k = 0; k < n; k++) {
    s.setAzimuth(sim.sets[k].azimuthDeg);
    s.addSamples(sim.sets[k]);
  }
  return s;
}

/** Restores `s` in a fresh page and exports its batch summary: the CSV's lines split into fields (no quoted commas in these). */
async function exportSummary(s) {
  const { page, context, errors } = await env.open();
  try {
    await page.evaluate((t) => localStorage.setItem('magcal.session', t), JSON.stringify(s));
    await page.reload();
    await page.waitForSelector('body[data-ready="true"]');
    await page.click('#restore-yes');
    await page.waitForFunction((n) => window.magcalApp.session?.totalSamples === n, s.totalSamples);
    const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#export-summary')]);
    const text = await readFile(await dl.path(), 'utf8');
    const doc = await page.evaluate(() => JSON.stringify(window.magcalApp.session));
    assert.deepEqual(errors, []);
    return { text, doc };
  } finally {
    await context.close();
  }
}

test('export batch summary: the CLI columns, the numbers of calibrateMany()', async () => {
  const s = session(8);
  const { text, doc } = await exportSummary(s);
  const lines = text.split('\n');
  assert.equal(lines.length, 3, text);
  assert.equal(lines[0], SUMMARY_COLUMNS.join(','), 'the header of magcal batch --summary');
  assert.equal(lines[2], '');
  const row = Object.fromEntries(lines[1].split(',').map((v, i) => [SUMMARY_COLUMNS[i], v]));
  assert.equal(row.unit, `session-${s.checksum()}`);
  assert.equal(row.status, 'ok', row.message);
  // The hash of the session document as it was at the export (it carries
  // its time, savedAt, so a later copy differs): a SHA-256, of a document
  // with the same samples.
  assert.match(row.input_sha256, /^[0-9a-f]{64}$/);
  assert.notEqual(row.input_sha256, createHash('sha256').update('').digest('hex'));
  assert.equal(JSON.parse(doc).totalSamples, s.totalSamples);
  assert.match(row.created_utc, /^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ$/);
  const [want] = m.calibrateMany([{ unit: row.unit, sets: s.selectedSets(), options: s.options.calibrateOptions }]);
  const K = want.calibration.K, b = want.calibration.b;
  assert.deepEqual([row.k11, row.k12, row.k21, row.k22, row.b_x, row.b_y].map(Number), [K[0][0], K[0][1], K[1][0], K[1][1], b[0], b[1]]);
  assert.equal(row.grade, want.calibration.report.quality.grade);
  assert.equal(Number(row.samples_used), want.calibration.report.azimuths.reduce((n, a) => n + a.used, 0));
  s.close();
});

test('export batch summary: a session missing azimuths is a failed row naming them', async () => {
  const s = session(3);
  const { text } = await exportSummary(s);
  const [header, line] = text.split('\n');
  assert.equal(header, SUMMARY_COLUMNS.join(','));
  // The message holds commas (the azimuths): a quoted field.
  const status = SUMMARY_COLUMNS.indexOf('status');
  const fields = line.match(/("([^"]|"")*"|[^,]*)(,|$)/g).map((f) => f.replace(/,$/, ''));
  assert.equal(fields[status], 'failed', line);
  assert.match(fields[status + 1], /^"no complete turn yet at azimuths 135°.*315°/);
  for (const c of ['grade', 'k11', 'b_y']) assert.equal(fields[SUMMARY_COLUMNS.indexOf(c)], '', c);
  s.close();
});
