// A page calibrated from a simulated rig and running the live check on a
// new turn with an encoder column, shared by the certificate and the
// correction tests; and axe-core's violations (as app.test.mjs).
import { writeFile, rm } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join, basename } from 'node:path';
import { pathToFileURL } from 'node:url';
import { here, importFile, chunks } from './helpers.mjs';

const js = process.env.MAGCAL_JS ? pathToFileURL(`${process.env.MAGCAL_JS}/`).href : new URL('../../js/', import.meta.url).href;
const { createMagcal } = await import(new URL('src/index.node.js', js));
export const m = await createMagcal({ simulator: 'atStart' });

/** axe-core's violations on the page as it is now. */
export async function axe(page) {
  if (!(await page.evaluate(() => 'axe' in window))) await page.addScriptTag({ path: here('./node_modules/axe-core/axe.min.js') });
  const r = await page.evaluate(() => window.axe.run(document, { resultTypes: ['violations'] }));
  return r.violations.map((v) => `${v.id} (${v.impact}): ${v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join(' | ')}`);
}

/**
 * The simulated rig (seed 33) imported and calibrated, then two new turns at
 * 90° through the live check with an encoder column: the true roll plus a
 * 12.5° mounting offset plus `deviation(trueRollDeg)` degrees. Resolves
 * when the deviation card counts every live sample.
 */
export async function liveCheckedPage(env, { deviation = () => 0 } = {}) {
  const opened = await env.open();
  const { page } = opened;
  const sim = m.simulate({ seed: 33 });
  const path = join(tmpdir(), `magcal-live-${process.pid}-${Date.now()}.csv`);
  await writeFile(path, `t,azimuth_deg,x,y\n${sim.sets.map((s) => Array.from(s.x, (x, i) => `${s.t[i]},${s.azimuthDeg},${x},${s.y[i]}`).join('\n')).join('\n')}\n`);
  try {
    await importFile(page, basename(path), { path });
  } finally {
    await rm(path, { force: true });
  }
  await page.keyboard.press('c');
  await page.waitForSelector('#cal-values', { timeout: 30_000 });
  await page.click('#connect');
  await page.waitForFunction(() => window.__serialMock.current?.readable);
  // Two turns: at one heading the correction's held-out test is one turn
  // predicted from the other (docs/method.md, "The deviation correction").
  const live = m.simulate({ seed: 34, azimuthsDeg: [90], turnsPerAzimuth: 2 }).sets[0];
  await page.fill('#live-ref', 'enc');
  await page.fill('#live-heading', '90');
  await page.click('#live-start');
  await page.waitForSelector('#live-panel[data-running="true"]');
  let text = 't,x,y,enc\n';
  for (let i = 0; i < live.x.length; i++) text += `${live.t[i]},${live.x[i]},${live.y[i]},${live.trueRollDeg[i] + 12.5 + deviation(live.trueRollDeg[i])}\n`;
  await page.evaluate((c) => window.__serialMock.push(c, 1), chunks(text, 9));
  await page.waitForFunction((n) => Number(document.querySelector('#live-values').dataset.n) === n, live.x.length, { timeout: 30_000 });
  await page.waitForFunction((n) => Number(document.querySelector('#live-card').dataset.samples) === n, live.x.length, { timeout: 20_000 });
  return { ...opened, m, live };
}
