// Importing a recorded file: pick it, see a preview of its first rows with
// the columns chosen (confirmed by the user for a file without a header),
// then the whole file is parsed in a worker (progress, Cancel import) and
// added in slices, with a report of everything that was left out and why.
import { previewFile, guessColumns, parseWholeFile, parserOptionsOf } from './importer.js';
import { placeSets, fitPlan, evenIndices } from './placement.js';
import { holdLabels } from './set-labels.js';
import { parserOptions } from './sources.js';
import { $, state, blocked, yieldToPage } from './page.js';
import { num, plural, MiB, escapeHtml } from './text.js';
import { report } from './status.js';
import { schedule } from './render.js';
import { updateBounds } from './plots.js';
import { startSaver, stopSaver, saveNow } from './saving.js';
import { freshSession, replaceSession } from './sessions.js';
import { stopSources } from './capture-control.js';

const form = $('source-form');
let preview = null;
// The most samples one import reads (48 bytes each while they are sorted
// per azimuth: 6,000,000 are 288 MB); more is reported as not read.
const PARSE_CEILING = 6_000_000;
/** Samples per task in the loops over a parsed file. */
const CHUNK = 100_000;
/** Files imported into a session (name, size, date), to warn before a second import. */
const imported = new WeakMap();
const fileKey = (f) => `${f.name}|${f.size}|${f.lastModified}`;

// Columns are counted from 0 everywhere (the parser's messages, the Source form).
function fillSelect(sel, names, value, none) {
  sel.innerHTML = (none ? '<option value="-1">none</option>' : '<option value="-1">choose…</option>') +
    names.map((n, j) => `<option value="${j}">${escapeHtml(n)}${/^column \d+$/.test(n) ? '' : ` (${j})`}</option>`).join('');
  sel.value = String(value);
}

function mappingFromDialog() {
  return { x: Number($('map-x').value), y: Number($('map-y').value), azimuth: Number($('map-azimuth').value), time: Number($('map-time').value) };
}

/** Fills the import dialog from a preview; the parser's own messages for lines it could not read (finishPreview). */
function showPreview(p) {
  preview = p;
  const m = p.mapping;
  $('import-title').textContent = `Import ${p.file.name}`;
  const parsed = p.batch.count;
  const perByte = parsed / Math.max(1, p.previewBytes);
  const estimate = p.whole ? parsed : Math.round(perByte * p.file.size);
  const layout = p.format === 'raw' ? `MotionCal / SensorLab Raw: lines, fields ${p.header.join(', ')}.`
    : p.format === 'keyvalue' ? `key-value lines, keys ${p.header.join(', ')}.`
    : `${p.hasHeader ? `header: ${p.header.join(', ')}` : 'no header line'}; ${plural(p.ncols, 'column')} separated by ${p.delimName}.`;
  $('import-summary').textContent = `${MiB(p.file.size)}; ${layout} ${p.whole ? 'The whole file' : 'The first part'} reads as ${plural(parsed, 'sample')}` +
    `${p.info.rejectedCount ? ` and ${plural(p.info.rejectedCount, 'unreadable line')}` : ''}${p.whole ? '' : `; about ${plural(estimate, 'sample')} in all`}.`;
  const warn = [];
  if (p.needsConfirm)
    warn.push(`This file has no header: check which columns hold x, y${m.azimuth >= 0 ? ', the azimuth' : ''} and the time. ` +
      'The choice below is a guess from the values (a column that only counts up is not x or y; without an azimuth column every row goes to the current azimuth).');
  const seen = imported.get(state.session)?.get(fileKey(p.file));
  if (seen) warn.push(`This file (same name, size and date) was already imported into this session at ${seen}: importing it again appends its samples twice.`);
  const budget = state.session.options.maxTotalSamples - state.session.totalSamples;
  if (estimate > budget) warn.push(`The session can take ${plural(Math.max(0, budget), 'more sample')} (its caps: ${plural(state.session.options.maxSamplesPerAzimuth, 'sample')} per azimuth, ${plural(state.session.options.maxTotalSamples, 'sample')} in all): after reading the file the page shows per azimuth what fits and offers to decimate evenly instead of cutting.`);
  fillSelect($('map-x'), p.names, m.x, false);
  fillSelect($('map-y'), p.names, m.y, false);
  fillSelect($('map-azimuth'), p.names, m.azimuth, true);
  fillSelect($('map-time'), p.names, m.time, true);
  // Labels in the azimuth column, or no azimuth at all: where the sets go.
  const labels = m.azimuth >= 0 ? p.labels : [];
  if (labels.length) {
    const place = placeSets(labels, state.session.azimuthsDeg);
    warn.push(place.error ? `The azimuth column holds labels: ${place.error}.`
      : `The azimuth column holds labels, one set each, ${place.rule}: ${labels.map((l, k) => `${l} (slot ${place.azimuths[k]}°)`).join(', ')}${p.whole ? '' : ' (the labels of the first part of the file; the rest are placed by the same rule)'}.`);
  }
  $('import-split-row').hidden = m.azimuth >= 0;
  $('import-warning').hidden = warn.length === 0;
  $('import-warning').textContent = warn.join(' ');
  if (p.format !== 'csv') return showParsedTable(p, m);
  // The table: the raw first lines, the chosen columns marked.
  const role = (j) => [m.x === j && 'x', m.y === j && 'y', m.azimuth === j && 'azimuth', m.time === j && 'time'].filter(Boolean).join(', ');
  const table = $('import-preview');
  table.tHead.innerHTML = `<tr><th scope="col">line</th>${p.names.map((n, j) => `<th scope="col" class="${role(j) ? 'used' : ''}">${escapeHtml(n)}${role(j) ? ` → ${role(j)}` : ''}</th>`).join('')}</tr>`;
  const bad = new Set(p.info.rejected.map((r) => r.line));
  table.tBodies[0].innerHTML = p.rows.map((r) => `<tr><th scope="row">${r.line}</th>${p.names.map((_, j) =>
    `<td class="${bad.has(r.line) ? 'bad' : role(j) ? 'used' : ''}">${escapeHtml(r.fields[j] ?? '')}</td>`).join('')}</tr>`).join('');
  finishPreview(p, m, parsed, estimate);
}

/**
 * Raw: and key-value lines: the fields are named inside each line, so the
 * table shows each line and what the parser read from it.
 */
function showParsedTable(p, m) {
  const b = p.batch;
  const table = $('import-preview');
  const lab = p.labels;
  const hasAz = m.azimuth >= 0;
  table.tHead.innerHTML = `<tr><th scope="col">line</th><th scope="col">text</th><th scope="col" class="used">x (${escapeHtml(p.names[m.x] ?? '?')})</th><th scope="col" class="used">y (${escapeHtml(p.names[m.y] ?? '?')})</th>` +
    `${hasAz ? `<th scope="col" class="used">azimuth (${escapeHtml(p.names[m.azimuth])})</th>` : ''}${m.time >= 0 ? `<th scope="col" class="used">time (${escapeHtml(p.names[m.time])})</th>` : ''}</tr>`;
  const rows = [];
  for (let i = 0; i < Math.min(b.count, 8); i++) {
    const text = p.lines[b.line[i] - 1] ?? '';
    const az = hasAz ? (b.label && b.label[i] >= 0 ? lab[b.label[i]] : b.azimuthDeg[i]) : null;
    rows.push(`<tr><th scope="row">${b.line[i]}</th><td class="text">${escapeHtml(text.length > 60 ? `${text.slice(0, 60)}…` : text)}</td><td class="used">${b.x[i]}</td><td class="used">${b.y[i]}</td>` +
      `${hasAz ? `<td class="used">${escapeHtml(String(az))}</td>` : ''}${m.time >= 0 ? `<td class="used">${b.t[i]}</td>` : ''}</tr>`);
  }
  table.tBodies[0].innerHTML = rows.join('');
  const parsed = b.count;
  const estimate = p.whole ? parsed : Math.round((parsed / Math.max(1, p.previewBytes)) * p.file.size);
  finishPreview(p, m, parsed, estimate);
}

function finishPreview(p, m, parsed, estimate) {
  const probs = p.info.rejected.slice(0, 6).map((r) => `<li>line ${r.line}: ${escapeHtml(r.message)}</li>`).join('');
  $('import-problems').innerHTML = p.error ? `<p class="status status-error">${escapeHtml(p.error)}</p>`
    : p.info.rejectedCount ? `<p class="status ${parsed ? 'status-warn' : 'status-error'}">${plural(p.info.rejectedCount, 'line')} of the preview could not be read${parsed ? '' : ': nothing would be imported'}:</p><ul>${probs}</ul>` : '';
  const azimuths = m.azimuth >= 0 ? [...new Set(p.batch.azimuthDeg)].filter(Number.isFinite) : [];
  $('import-append-label').textContent = m.azimuth >= 0 && p.labels.length ? 'appended to this session, each labelled set at its azimuth (above)'
    : m.azimuth >= 0 ? `appended to this session, each row at its own azimuth (${azimuths.slice(0, 8).map((a) => `${a}°`).join(', ')}${azimuths.length > 8 ? ', …' : ''})`
    : `appended to this session at the current azimuth, ${state.session.currentAzimuthDeg}°`;
  const placeError = m.azimuth >= 0 && p.labels.length && placeSets(p.labels, state.session.azimuthsDeg).error;
  const ok = m.x >= 0 && m.y >= 0 && m.x !== m.y && parsed > 0 && !placeError;
  $('import-confirm').disabled = !ok;
  $('import-confirm').textContent = ok ? `Import ${p.whole ? '' : 'about '}${plural(estimate, 'sample')}` : 'Import';
}

export async function openImport(file) {
  if (blocked() || state.importJob) return;
  performance.mark('import:picked');
  try {
    const parser = parserOptions(form);
    let p = await previewFile(state.magcal, file, { parser });
    if (p.needsConfirm) {
      const guess = guessColumns(p.dataRows, p.ncols);
      p = { ...(await previewFile(state.magcal, file, { parser, mapping: guess })), needsConfirm: true };
    }
    // The dialog's first layout in a task of its own, not after the parse.
    await yieldToPage();
    showPreview(p);
    performance.mark('import:preview');
    $('import-dialog').showModal();
    (p.needsConfirm ? $('map-x') : $('import-confirm').disabled ? $('import-cancel') : $('import-confirm')).focus();
  } catch (e) {
    report('error', `Could not read ${file.name}: ${e.message}`);
  }
}

export async function remap() {
  const m = mappingFromDialog();
  const p = await previewFile(state.magcal, preview.file, { parser: parserOptions(form), mapping: m, names: preview.format === 'csv' ? [] : preview.header });
  showPreview({ ...p, needsConfirm: preview.needsConfirm });
}

export function closeImportDialog() {
  $('import-dialog').close();
  $('import-button').focus();
}

/** The session azimuth of every parsed sample, or the reason there is none (splitting into turns, placing labels). */
function targetsOf(r, m, p, target, split) {
  const c = r.columns;
  const n = r.samples;
  if (split) {
    // The core's turn splitter (the CLI's --sets turns): one set per complete turn.
    const sets = state.magcal.splitTurns({ count: n, x: c.x, y: c.y, line: c.line });
    const place = placeSets(sets.map((s) => s.label), target.azimuthsDeg);
    if (place.error) return { error: place.error };
    // Each sample found again by its line number (lines increase through the file).
    const find = (line) => {
      let lo = 0, hi = n - 1;
      while (lo < hi) {
        const mid = (lo + hi) >> 1;
        if (c.line[mid] < line) lo = mid + 1; else hi = mid;
      }
      return lo;
    };
    const az = new Float64Array(n).fill(NaN);
    sets.forEach((s, k) => { for (let i = 0; i < s.line.length; i++) az[find(s.line[i])] = place.azimuths[k]; });
    const inTurns = sets.reduce((a, s) => a + s.x.length, 0);
    return { az, names: sets.map((s) => s.label), place, outside: n - inTurns };
  }
  const labels = r.labels ?? [];
  if (m.azimuth >= 0 && labels.length) {
    const place = placeSets(labels, target.azimuthsDeg);
    if (place.error) return { error: place.error };
    const az = new Float64Array(n);
    for (let i = 0; i < n; i++) az[i] = c.label[i] >= 0 ? place.azimuths[c.label[i]] : target.currentAzimuthDeg;
    return { az, names: labels, place, outside: 0 };
  }
  // A row without an azimuth goes to the current one (NaN in the column).
  const cur = target.currentAzimuthDeg;
  if (m.azimuth < 0) return { az: new Float64Array(n).fill(cur), names: null, place: null, outside: 0 };
  const az = c.azimuthDeg;
  for (let i = 0; i < n; i++) if (az[i] !== az[i] || az[i] === Infinity || az[i] === -Infinity) az[i] = cur;
  return { az, names: null, place: null, outside: 0 };
}

/** Asks what to do when the file brings more than the caps take: decimate evenly, keep the first, or cancel. */
function askFit(plan, name, caps) {
  const d = $('fit-dialog');
  $('fit-text').textContent = `${name} brings ${plural(plan.kept + plan.dropped, 'sample')}; the session takes ${plural(caps.maxSamplesPerAzimuth, 'sample')} per azimuth and ${plural(caps.maxTotalSamples, 'sample')} in all, ` +
    `so ${plural(plan.kept, 'sample')} fit and ${plural(plan.dropped, 'sample')} would not.`;
  $('fit-table').tBodies[0].innerHTML = plan.rows.map((r) => `<tr data-az="${r.az}"><th scope="row">${r.az}°</th><td>${num(r.n)}</td><td>${num(r.keep)}</td><td>${num(r.n - r.keep)}</td>` +
    `<td>${r.keep < r.n && r.keep > 0 ? `every ${(r.n / r.keep).toFixed(2)}th` : r.keep === 0 ? 'none fit' : 'all'}</td></tr>`).join('');
  d.showModal();
  $('fit-decimate').focus();
  return new Promise((resolve) => {
    const done = (v) => () => { d.close(); resolve(v); };
    $('fit-decimate').onclick = done('decimate');
    $('fit-first').onclick = done('first');
    $('fit-cancel').onclick = done('cancel');
    d.oncancel = (e) => { e.preventDefault(); done('cancel')(); };
  });
}

/**
 * Each sample's set as an index (-1: no azimuth), found in the map only
 * where the azimuth changes (rows of one azimuth come together), so 800,000
 * samples are a few ms; with the samples per set. 100,000 samples per task.
 */
async function setIndex(azs, n) {
  const setOf = new Int32Array(n).fill(-1);
  const index = new Map();
  const counts = [];
  let lastAz = NaN, lastSet = -1;
  for (let i = 0; i < n; i++) {
    if (i % CHUNK === CHUNK - 1) await yieldToPage();
    const az = azs[i];
    if (az !== az) continue; // NaN: no set
    if (az !== lastAz) {
      let k = index.get(az);
      if (k === undefined) index.set(az, (k = counts.length)), counts.push(0);
      lastAz = az, lastSet = k;
    }
    setOf[i] = lastSet;
    counts[lastSet]++;
  }
  return { setOf, index, counts };
}

/** Which samples are kept (mask[i] = 1): per azimuth all, the first `keep`, or `keep` spread evenly. */
async function keptMask(setOf, index, plan, how, n) {
  const rowOf = [...index].map(([az]) => plan.rows.find((row) => row.az === az));
  const keepN = Int32Array.from(rowOf, (row) => row.keep);
  const picks = rowOf.map((row) => (how === 'decimate' && row.keep < row.n ? evenIndices(row.n, row.keep) : null));
  const seen = new Int32Array(rowOf.length);
  const pos = new Int32Array(rowOf.length);
  const mask = new Uint8Array(n);
  let kept = 0;
  for (let i = 0; i < n; i++) {
    if (i % CHUNK === CHUNK - 1) await yieldToPage();
    const k = setOf[i];
    if (k < 0) continue;
    const j = seen[k]++;
    const pick = picks[k];
    let take;
    if (pick) {
      take = pos[k] < pick.length && pick[pos[k]] === j;
      if (take) pos[k]++;
    } else take = j < keepN[k];
    if (take) (mask[i] = 1), kept++;
  }
  return { mask, kept };
}

/** The kept samples' columns (x, y, t, azimuth). */
async function keptColumns(r, mask, kept, az, useT) {
  const c = r.columns;
  const cols = { x: new Float64Array(kept), y: new Float64Array(kept), t: new Float64Array(kept), az: new Float64Array(kept) };
  for (let i = 0, k = 0; i < r.samples; i++) {
    if (i % CHUNK === CHUNK - 1) await yieldToPage();
    if (!mask[i]) continue;
    cols.x[k] = c.x[i], cols.y[k] = c.y[i], cols.t[k] = useT ? c.t[i] : NaN, cols.az[k] = az[i];
    k++;
  }
  return cols;
}

/**
 * Adds the columns to the session in slices, in bulk mode: the live fit is
 * refitted every 4,096 samples instead of after each one, and coverage
 * (O(n) per call) is computed once per azimuth at the end, so no slice
 * blocks the page. `progress(j)` about every 10 ms; stops when `stopped()`.
 */
async function addInBulk(target, cols, kept, useT, stopped, progress) {
  const o = target.options;
  const keep = { refitEvery: o.refitEvery, coverageIntervalMs: o.coverageIntervalMs };
  o.refitEvery = Math.max(keep.refitEvery, 4096);
  o.coverageIntervalMs = 1e12;
  const SLICE = 2048;
  let added = 0, addError = '';
  let last = performance.now();
  try {
    for (let i = 0; i < kept && !stopped(); i += SLICE) {
      const j = Math.min(kept, i + SLICE);
      try {
        added += target.addSamples({ x: cols.x.subarray(i, j), y: cols.y.subarray(i, j), t: useT ? cols.t.subarray(i, j) : undefined, azimuthDeg: cols.az.subarray(i, j) });
      } catch (e) {
        added += e.details?.accepted ?? 0;
        addError = e.message;
        break;
      }
      if (performance.now() - last > 10) {
        progress(j);
        await yieldToPage();
        last = performance.now();
      }
    }
  } finally {
    Object.assign(o, keep);
  }
  return { added, addError };
}

/** After the samples are in: each azimuth refitted, its coverage measured and its bounding box made, one per task. */
async function measureImported(target) {
  for (const a of target.azimuthsDeg) {
    const set = target.sets.get(a);
    if (set.count >= 6) set.refit();
    set.coverageAt = -1;
    target.updateCoverage(set, true);
    updateBounds(set);
    await yieldToPage();
  }
}

/** Parses the confirmed file in a worker, then adds its samples in slices (the page keeps responding). */
export async function runImport() {
  const p = preview;
  const m = mappingFromDialog();
  const split = m.azimuth < 0 && $('import-split').checked;
  const replace = $('import-mode-replace').checked;
  performance.mark('import:confirmed');
  closeImportDialog();
  const session = state.session;
  const target = replace ? freshSession({ azimuthsDeg: session.azimuthsDeg, turnSelection: session.options.turnSelection }) : session;
  if (!replace) stopSources();
  // No autosave while the samples go in (one save at the end).
  if (!replace) stopSaver();
  const run = $('import-run');
  run.hidden = false;
  const label = $('import-progress-label');
  const bar = $('import-progress');
  label.textContent = `Reading ${p.file.name}…`;
  bar.value = 0;
  let stop = false;
  const names = p.format === 'csv' ? [] : p.header;
  // The whole file is read (up to PARSE_CEILING) before anything is added,
  // so that what does not fit under the session's caps is known per
  // azimuth and can be decimated evenly instead of cut.
  const job = parseWholeFile(state.magcal, p.file, { parser: parserOptionsOf(m, parserOptions(form).delimiter, names), maxSamples: PARSE_CEILING }, (done, total, samples) => {
    bar.value = done / total;
    label.textContent = `Reading ${p.file.name}: ${MiB(done)} of ${MiB(total)}, ${plural(samples, 'sample')}`;
  });
  state.importJob = { cancel: () => { stop = true; job.cancel(); } };
  schedule();
  let r;
  let added = 0;
  let addError = '';
  let outcome = null;
  try {
    r = await job.promise;
    performance.mark('import:parsed');
    if (!r.cancelled && !stop && !r.error) {
      const where = targetsOf(r, m, p, target, split);
      if (where.error) {
        r = { ...r, error: where.error };
        throw Object.assign(new Error(where.error), { placed: true });
      }
      const n = r.samples;
      const { setOf, index, counts } = await setIndex(where.az, n);
      const incoming = new Map([...index].map(([az, k]) => [az, counts[k]]));
      await yieldToPage();
      const caps = target.options;
      const plan = fitPlan(incoming, (a) => target.sets.get(a)?.count ?? 0, caps, target.totalSamples);
      let how = 'all';
      if (plan.cut) {
        run.hidden = true;
        how = await askFit(plan, p.file.name, caps);
        run.hidden = false;
        if (how === 'cancel') stop = true;
      }
      outcome = { plan, how, where, split };
      if (!stop && where.names) holdLabels(target, where.names, where.place.azimuths);
      if (!stop) {
        const { mask, kept } = await keptMask(setOf, index, plan, how, n);
        await yieldToPage();
        const useT = m.time >= 0;
        const cols = await keptColumns(r, mask, kept, where.az, useT);
        state.importJob.adding = true;
        ({ added, addError } = await addInBulk(target, cols, kept, useT, () => stop, (j) => {
          bar.value = j / kept;
          label.textContent = `Adding samples: ${num(j)} of ${num(kept)}`;
        }));
        performance.mark('import:added');
        label.textContent = 'Fitting and measuring coverage…';
        await measureImported(target);
        performance.mark('import:coverage');
      }
    }
  } catch (e) {
    if (!e.placed) r = { error: e.message, rejected: [], rejectedCount: 0 };
  } finally {
    state.importJob = null;
    run.hidden = true;
    if (!replace && !state.restorePending && target === state.session) {
      startSaver();
      if (added) saveNow();
    }
  }
  const name = p.file.name;
  if (r.cancelled || (stop && added === 0)) {
    if (replace) target.close();
    report('info', `Import of ${name} cancelled: nothing was added.`);
    $('import-report').innerHTML = '';
  } else {
    if (added > 0) {
      if (!imported.has(target)) imported.set(target, new Map());
      imported.get(target).set(fileKey(p.file), new Date().toLocaleTimeString());
    }
    if (replace && added > 0) replaceSession(target, `Imported ${name} into a new session; the previous one can be brought back.`);
    else if (replace) target.close();
    reportImport(name, r, added, addError, stop, m, target, outcome);
  }
  schedule();
  $('import-button').focus();
}

/** The import's outcome with the parser's own messages and, per azimuth, what was kept and what was not: nothing dropped silently. */
function reportImport(name, r, added, addError, stopped, m, target, outcome) {
  const parts = [];
  const where = outcome?.where?.names ? `at ${outcome.where.names.length} azimuths (${outcome.split ? 'split into turns' : 'labels'}, placed ${outcome.where.place.rule})`
    : m.azimuth >= 0 ? 'at the azimuths of its rows' : `at ${target.currentAzimuthDeg}°`;
  parts.push(added ? `Imported ${plural(added, 'sample')} from ${name} ${where}` : `Nothing imported from ${name}`);
  if (stopped) parts.push('(cancelled part-way: the samples added so far are kept)');
  const lines = [];
  if (r.error) lines.push(`The parser stopped: ${r.error}`);
  const plan = outcome?.plan;
  const dropped = plan ? plan.dropped : 0;
  if (plan?.cut && outcome.how !== 'cancel')
    lines.push(`${plural(dropped, 'sample')} of ${num(plan.kept + plan.dropped)} did not fit under the session's caps (${num(target.options.maxSamplesPerAzimuth)} per azimuth, ${num(target.options.maxTotalSamples)} in all) and were left out, ` +
      `${outcome.how === 'decimate' ? 'evenly spread (decimated)' : 'the last ones at each azimuth'}: ${plan.rows.filter((x) => x.keep < x.n).map((x) => `${x.az}° kept ${num(x.keep)} of ${num(x.n)}`).join(', ')}.`);
  if (outcome?.where?.outside) lines.push(`${plural(outcome.where.outside, 'sample')} outside a complete turn (before the first or after the last) ${outcome.where.outside === 1 ? 'was' : 'were'} not imported.`);
  if (r.capMessage) lines.push(`The file holds more than the page reads at once (${num(PARSE_CEILING)} samples; parser: ${r.capMessage}); ${plural(r.linesNotRead, 'more line')} of the file ${r.linesNotRead === 1 ? 'was' : 'were'} not imported.`);
  if (addError) lines.push(`Not all samples were added: ${addError}.`);
  if (r.rejectedCount) lines.push(`${plural(r.rejectedCount, 'line')} could not be read and ${r.rejectedCount === 1 ? 'was' : 'were'} skipped.`);
  const kind = added === 0 ? 'error' : lines.length ? 'warn' : 'ok';
  const first = r.rejected?.[0];
  report(kind, `${parts.join(' ')}.${lines.length ? ` ${lines[0]}` : ''}${!added && first && !r.error ? ` Line ${first.line}: ${first.message}` : ''}`, kind === 'error' ? 'import-failed' : 'imported');
  const list = (r.rejected ?? []).slice(0, 10).map((x) => `<li>line ${x.line}: ${escapeHtml(x.message)}</li>`).join('');
  const perAz = plan && added ? `<table class="preview kept" id="import-kept"><caption>Per azimuth</caption><thead><tr><th scope="col">azimuth</th><th scope="col">in the file</th><th scope="col">kept</th><th scope="col">left out</th></tr></thead><tbody>` +
    plan.rows.map((x) => { const k = outcome.how === 'all' || outcome.how === 'decimate' || outcome.how === 'first' ? x.keep : 0; return `<tr data-az="${x.az}" data-n="${x.n}" data-kept="${k}"><th scope="row">${x.az}°</th><td>${num(x.n)}</td><td>${num(k)}</td><td>${num(x.n - k)}</td></tr>`; }).join('') + '</tbody></table>' : '';
  $('import-report').innerHTML = (lines.length > 1 || r.rejectedCount || perAz)
    ? `<details${added && !plan?.cut ? '' : ' open'}><summary>What was kept from ${escapeHtml(name)} and what was left out</summary>${perAz}${lines.map((l) => `<p>${escapeHtml(l)}</p>`).join('')}` +
      (list ? `<ul>${list}</ul>${r.rejectedCount > 10 ? `<p>… and ${plural(r.rejectedCount - 10, 'more line')} (${r.rejected.length < r.rejectedCount ? 'not all kept in detail' : 'same kinds'}).</p>` : ''}` : '') + '</details>'
    : '';
}

export const cancelImport = () => state.importJob?.cancel();
