// Layout and wording of the figures and the report (issue 33): no axis
// title over a tick label in Figs. 3 and 5, checked on the boxes the plot
// laid out (canvas.__layout), with numbers wide enough to have run into the
// title before; every figure of the report with its unit, one unit per
// quantity. MAGCAL_APP_ROOT=/work/main (say) serves the page before, for
// the "before" screenshots.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { writeFile, rm } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join, basename } from 'node:path';
import { launch, OUT, importFile, frames } from './helpers.mjs';
import { m } from './live-helpers.mjs';

let env;
before(async () => {
  env = await launch();
});
after(async () => {
  await env?.close();
});

const overlaps = (a, b) => a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
const tag = process.env.MAGCAL_APP_ROOT ? 'before' : 'after';

/** The simulated rig scaled by `k` and moved by (dx, dy) counts, as azimuth_deg,x,y. */
async function scaledCsv(k, dx, dy) {
  const sim = m.simulate({ seed: 33 });
  const path = join(tmpdir(), `magcal-layout-${process.pid}-${k}.csv`);
  await writeFile(path, `azimuth_deg,x,y\n${sim.sets.map((s) => Array.from(s.x, (x, i) => `${s.azimuthDeg},${k * x + dx},${k * s.y[i] + dy}`).join('\n')).join('\n')}\n`);
  return path;
}

for (const [name, k, dx, dy, width] of [['wide numbers (−40000 counts)', 25, -60_000, -10_000, 1366], ['a 390 px phone', 25, -60_000, -10_000, 390], ['the bundled scale', 1, 0, 0, 1366]]) {
  test(`Figs. 3 and 5: axis titles clear of the tick labels, ${name}`, { timeout: 120_000 }, async () => {
    const path = await scaledCsv(k, dx, dy);
    const { page, context, errors } = await env.open({ width });
    try {
      await importFile(page, basename(path), { path });
      await page.keyboard.press('c');
      await page.waitForSelector('#cal-values', { timeout: 30_000 });
      await frames(page);
      await page.locator('.plots').screenshot({ path: `${OUT}70-axes-${width}-${k}-${tag}.png` });
      for (const id of ['plot-raw', 'plot-translated']) {
        const l = await page.evaluate((i) => document.getElementById(i).__layout, id);
        assert.ok(l, `${id}: the plot's layout is kept`);
        const size = await page.evaluate((i) => { const c = document.getElementById(i); return { w: c.clientWidth, h: c.clientHeight }; }, id);
        assert.ok(l.ticks.y.length >= 3 && l.ticks.x.length >= 3, `${id}: ticks on both axes`);
        for (const [axis, title] of [['x', l.titles.x], ['y', l.titles.y]]) {
          assert.ok(title.x >= 0 && title.y >= 0 && title.x + title.w <= size.w && title.y + title.h <= size.h, `${id}: the ${axis} title inside the canvas ${JSON.stringify(title)}`);
          for (const t of [...l.ticks.x, ...l.ticks.y]) assert.ok(!overlaps(title, t), `${id}: the ${axis} title ${JSON.stringify(title)} overlaps the tick label ${JSON.stringify(t)}`);
        }
        for (const t of l.ticks.y) assert.ok(t.x >= 0 && t.x + t.w <= l.frame.x, `${id}: y tick '${t.text}' between the canvas edge and the frame`);
        if (k === 25) assert.ok(l.ticks.y.some((t) => t.text.length >= 6), `${id}: the case has wide y labels (${l.ticks.y.map((t) => t.text).join(' ')})`);
      }
      // Fig. 4: every centre's label inside the frame it is clipped to.
      const fig4 = await page.evaluate(() => { const c = document.getElementById('plot-centres'); return { labels: c.__labels, frame: c.__layout.frame }; });
      assert.equal(fig4.labels.length, 8);
      for (const b of fig4.labels) assert.ok(b.x >= fig4.frame.x && b.x + b.w <= fig4.frame.x + fig4.frame.w && b.y >= fig4.frame.y && b.y + b.h <= fig4.frame.y + fig4.frame.h, `Fig. 4: label ${b.text} ${JSON.stringify(b)} inside the frame ${JSON.stringify(fig4.frame)}`);
      assert.deepEqual(errors, []);
    } finally {
      await context.close();
      await rm(path, { force: true });
    }
  });
}

test('the report: every figure with its unit, the unit in the column headers only, one unit per quantity (degrees, the samples\' unit)', { timeout: 120_000 }, async () => {
  const path = await scaledCsv(1, 0, 0);
  const { page, context, errors } = await env.open();
  try {
    await page.selectOption('#unit', 'µT');
    await importFile(page, basename(path), { path });
    await page.keyboard.press('c');
    await page.waitForSelector('#cal-values', { timeout: 30_000 });
    await page.locator('#report').screenshot({ path: `${OUT}71-report-units-${tag}.png` });
    const heads = await page.locator('#report table.azimuth-report th').allTextContents();
    assert.deepEqual(heads, ['Azimuth (°)', 'Samples', 'Used', 'Raw centre (µT)', 'd_i (µT)', 'Semi-axes (µT)', 'RMS residual (µT)', 'Coverage (°)', 'Turns', 'Roll RMS (°)']);
    const cells = await page.locator('#report table.azimuth-report td').allTextContents();
    assert.equal(cells.length, 80);
    for (const c of cells) assert.match(c, /^[−\d.,/ -]+$/, `a cell is a bare number: '${c}'`);
    const metrics = Object.fromEntries(await page.evaluate(() => [...document.querySelectorAll('#report dl.metrics dt')].map((dt) => [dt.textContent, dt.nextElementSibling.textContent])));
    for (const k of ['Optimal centre c*', 'Centre spread, raw', 'Centre spread, translated', 'Output radius']) assert.match(metrics[k], /^[-\d., ]+ µT$/, `${k}: '${metrics[k]}'`);
    assert.match(metrics['Predicted roll error (RMS)'], /^\d+\.\d{3}°$/);
    assert.equal(await page.textContent('#cal-values h3:nth-of-type(1)'), 'K');
    assert.match(await page.locator('#cal-values h3').nth(1).textContent(), /^b \(µT\)$/);
    // The core's own sentences (the text report, the grade's reasons) are shown as the CLI prints them.
    const outside = await page.evaluate(() => { const r = document.querySelector('#report').cloneNode(true); r.querySelector('#report-text')?.remove(); r.querySelector('#cal-values ul')?.remove(); return r.textContent; });
    assert.doesNotMatch(outside, /counts/, 'no second unit for the samples');
    assert.doesNotMatch(outside, / deg\b/, 'degrees written one way (°)');
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
    await rm(path, { force: true });
  }
});
