// Where the page's long main-thread tasks go while importing and calibrating
// 8 x 100,000 samples: the same steps as the `never frozen` test of
// responsive.test.mjs, recorded with Chromium's tracing (timeline, GC and the V8
// sampling profiler), then every main-thread task over LIMIT ms is listed
// with what ran inside it (trace events by total time, and the functions
// the sampling profiler saw, by self time).
// Usage: node tests/browser/profile-longtasks.mjs [LIMIT_MS]   (default 50)
// Writes the raw trace to tests/browser/out/longtasks-trace.json.
import { readFile } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { launch, OUT, importFile, frames, writeBigCsv, mainThread } from './helpers.mjs';

const LIMIT_MS = Number(process.argv[2] ?? 50);
import { pathToFileURL } from 'node:url';
// MAGCAL_JS: another copy of js/ for the Node side (as in app.test.mjs).
const js = process.env.MAGCAL_JS ? pathToFileURL(`${process.env.MAGCAL_JS}/`).href : new URL('../../js/', import.meta.url).href;
const { createMagcal } = await import(new URL('src/index.node.js', js));
const m = await createMagcal({ simulator: 'atStart' });
const path = join(tmpdir(), 'big-profile.csv');
await writeBigCsv(m, path);

const env = await launch();
const { page, context, errors } = await env.open();
const tracePath = join(OUT, 'longtasks-trace.json');
try {
  await page.evaluate(() => {
    window.__longTasks = [];
    new PerformanceObserver((l) => { for (const e of l.getEntries()) window.__longTasks.push({ start: e.startTime, ms: e.duration }); }).observe({ type: 'longtask' });
  });
  await env.browser.startTracing(page, {
    path: tracePath, screenshots: false,
    categories: ['devtools.timeline', 'disabled-by-default-devtools.timeline', 'v8', 'v8.execute', 'disabled-by-default-v8.gc',
      'disabled-by-default-v8.cpu_profiler', 'blink.user_timing', 'toplevel'],
  });
  await page.evaluate(() => performance.mark('profile:import-start'));
  const status = await importFile(page, 'big-profile.csv', { path }).catch(async (e) => {
    console.log('import did not finish:', await page.evaluate(() => ({ status: document.querySelector('#source-status').textContent,
      run: document.querySelector('#import-progress-label').textContent, dialog: !!document.querySelector('dialog[open]') })), errors);
    throw e;
  });
  await page.evaluate(() => performance.mark('profile:calibrate-start'));
  await page.keyboard.press('c');
  await page.waitForSelector('#cal-values', { timeout: 60_000 });
  await frames(page);
  await page.waitForTimeout(300);
  await env.browser.stopTracing();
  const observed = await page.evaluate(() => window.__longTasks);
  console.log(status.trim());
  console.log(`longtask entries (PerformanceObserver): ${observed.map((e) => Math.round(e.ms)).join(', ') || 'none'}`);
  if (errors.length) console.log('page errors:', errors);
} finally {
  await context.close();
  await env.close();
}

// ---- Analysis ----------------------------------------------------------------
const trace = JSON.parse(await readFile(tracePath, 'utf8'));
const events = trace.traceEvents ?? trace;
const { key: mainKey, events: main, tasks: outer, marks } = mainThread(trace, LIMIT_MS);
// The sampling profiler's samples, with times on the trace clock.
const nodes = new Map();
const samples = [];
// The main thread's profile (each thread has its own id; its chunks come from a helper thread).
const mainProfiles = new Set(events.filter((x) => x.name === 'Profile' && `${x.pid}:${x.tid}` === mainKey).map((x) => x.id));
for (const e of events.filter((x) => x.name === 'ProfileChunk' && `${x.pid}` === mainKey.split(':')[0] && mainProfiles.has(x.id))) {
  const d = e.args?.data;
  if (!d) continue;
  for (const n of d.cpuProfile?.nodes ?? []) nodes.set(`${e.id}:${n.id}`, { ...n, key: `${e.id}:${n.id}`, parentKey: n.parent !== undefined ? `${e.id}:${n.parent}` : null });
  const prof = events.find((x) => x.name === 'Profile' && x.id === e.id);
  let ts = (samples.lastTs?.[e.id]) ?? prof?.args?.data?.startTime ?? e.ts;
  const ids = d.cpuProfile?.samples ?? [];
  const deltas = d.timeDeltas ?? [];
  for (let i = 0; i < ids.length; i++) {
    ts += deltas[i] ?? 0;
    samples.push({ ts, node: `${e.id}:${ids[i]}` });
  }
  samples.lastTs = { ...(samples.lastTs ?? {}), [e.id]: ts };
}
const label = (n) => {
  const f = n?.callFrame;
  if (!f) return '?';
  const file = (f.url ?? '').split('/').slice(-2).join('/');
  return `${f.functionName || '(anonymous)'} ${file}${f.lineNumber >= 0 ? `:${f.lineNumber + 1}` : ''}`;
};
const stackOf = (key) => {
  const out = [];
  for (let n = nodes.get(key); n && out.length < 6; n = nodes.get(n.parentKey)) if (n.callFrame?.functionName !== '(root)') out.push(label(n));
  return out;
};

const ms = (us) => (us / 1000).toFixed(1);
const markAt = (ts) => marks.filter((k) => k.ts <= ts).at(-1)?.name ?? '(before the marks)';
console.log(`\n${outer.length} main-thread tasks over ${LIMIT_MS} ms (trace), thread ${mainKey}`);
for (const t of outer) {
  const end = t.end;
  const inside = main.filter((e) => e.ts >= t.ts && e.ts + (e.dur ?? 0) <= end && !(e.ts === t.ts && e.ts + e.dur === end && /RunTask/.test(e.name)));
  // Time by event name inside the task (an event nested in one of the same name counted once).
  const byName = new Map();
  for (const e of inside) {
    if (!e.dur || inside.some((o) => o !== e && o.name === e.name && o.ts <= e.ts && o.ts + o.dur >= e.ts + e.dur && o.dur > e.dur)) continue;
    const fn = e.args?.data?.functionName || '';
    const k = `${e.name}${fn ? ` (${fn})` : ''}`;
    const o = byName.get(k) ?? { dur: 0, tdur: 0 };
    byName.set(k, { dur: o.dur + e.dur, tdur: o.tdur + (e.tdur ?? 0) });
  }
  const gc = inside.filter((e) => /GC|Scavenge|MarkCompact/i.test(e.name) && !inside.some((o) => o !== e && /GC|Scavenge|MarkCompact/i.test(o.name) && o.ts <= e.ts && o.ts + o.dur >= e.ts + e.dur && o.dur > e.dur));
  const gcUs = gc.reduce((a, e) => a + e.dur, 0);
  console.log(`\n== task ${t.wallMs.toFixed(1)} ms (thread CPU ${t.cpuMs.toFixed(1)} ms) at +${ms(t.ts - (marks[0]?.ts ?? t.ts))} ms after ${markAt(t.ts)}; GC inside: ${ms(gcUs)} ms`);
  for (const [k, v] of [...byName].sort((a, b) => b[1].dur - a[1].dur).slice(0, 12)) console.log(`   ${ms(v.dur).padStart(7)} ms (CPU ${ms(v.tdur).padStart(6)})  ${k}`);
  const self = new Map();
  const stacks = new Map();
  let n = 0;
  for (const s of samples) {
    if (s.ts < t.ts || s.ts > end) continue;
    n++;
    const node = nodes.get(s.node);
    const l = label(node);
    self.set(l, (self.get(l) ?? 0) + 1);
    if (!stacks.has(l)) stacks.set(l, stackOf(s.node).slice(1, 4).join(' < '));
  }
  if (n) {
    console.log(`   sampled functions (self, ${n} samples):`);
    for (const [k, v] of [...self].sort((a, b) => b[1] - a[1]).slice(0, 8)) console.log(`   ${String(Math.round((100 * v) / n)).padStart(5)} %  ${k}${stacks.get(k) ? `  < ${stacks.get(k)}` : ''}`);
  }
}
