// Importing a recorded file: pick it, see a preview of its first rows with
// the columns chosen (confirmed by the user for a file without a header),
// then the whole file is parsed in a worker (progress, Cancel import) and
// added in slices, with a report of everything that was left out and why.
import { previewFile, guessColumns, parseWholeFile, parserOptionsOf } from './importer.js';
import { placeSets, fitPlan, evenIndices } from './placement.js';
import { holdLabels } from './set-labels.js';
import { parserOptions } from './sources.js';
import { $, $as, $within, state, blocked, yieldToPage, sourceForm } from './page.js';
import { num, plural, MiB, escapeHtml, messageOf, thrown } from './text.js';
import { report } from './status.js';
import { schedule } from './render.js';
import { updateBounds } from './plots.js';
import { startSaver, stopSaver, saveNow } from './saving.js';
import { freshSession, replaceSession } from './sessions.js';
import { stopSources } from './capture-control.js';

/** @typedef {import('./session-internals').AppSession} AppSession */
/** @typedef {import('./importer.js').Mapping} Mapping */
/** @typedef {import('./parse-file.js').ParsedFile} ParsedFile */
/** @typedef {import('../index.d.ts').RejectedLine} RejectedLine */
/** A file's preview, as the dialog shows it. @typedef {Awaited<ReturnType<typeof previewFile>>} Preview */
/** @typedef {ReturnType<typeof fitPlan>} Plan */
/** What to do with samples over the caps. @typedef {'all' | 'decimate' | 'first' | 'cancel'} How */
/** An import that failed before or while its samples were placed. @typedef {{error: string, rejected: RejectedLine[], rejectedCount: number, cancelled?: undefined, capMessage?: undefined, linesNotRead?: undefined}} FailedImport */
/** @typedef {ParsedFile | import('./importer.js').CancelledParse | FailedImport} ImportResult */
/**
 * Where the parsed samples go: each one's session azimuth, the labelled sets' names and placement, the samples outside a turn;
 * or why they cannot be placed.
 * @typedef {{error: string, az?: undefined} | {error?: undefined, az: Float64Array, names: string[] | null,
 *   place: ReturnType<typeof placeSets> | null, outside: number}} Targets
 */
/** @typedef {Exclude<Targets, {error: string}>} Placed */
/** @typedef {{plan: Plan, how: How, where: Placed, split: boolean}} Outcome */
/** The kept samples' columns. @typedef {{x: Float64Array, y: Float64Array, t: Float64Array, az: Float64Array}} KeptColumns */

const form = sourceForm();
/** @type {Preview | null} */
let preview = null;
const select = (/** @type {string} */ id) => $as(id, HTMLSelectElement);
const button = (/** @type {string} */ id) => $as(id, HTMLButtonElement);
const dialog = (/** @type {string} */ id) => $as(id, HTMLDialogElement);
const table = (/** @type {string} */ id) => $as(id, HTMLTableElement);
const checked = (/** @type {string} */ id) => $as(id, HTMLInputElement).checked;
/** The preview the dialog shows (there is one while it is open). */
function shownPreview() {
  if (!preview) throw new Error('import: no preview shown');
  return preview;
}
// The most samples one import reads (48 bytes each while they are sorted
// per azimuth: 6,000,000 are 288 MB); more is reported as not read.
const PARSE_CEILING = 6_000_000;
/** Samples per task in the loops over a parsed file. */
const CHUNK = 100_000;
/** Files imported into a session (name, size, date), to warn before a second import. */
/** @type {WeakMap<AppSession, Map<string, string>>} */
const imported = new WeakMap();
const fileKey = (/** @type {File} */ f) => `${f.name}|${f.size}|${f.lastModified}`;

// Columns are counted from 0 everywhere (the parser's messages, the Source form).
/** @param {HTMLSelectElement} sel @param {string[]} names @param {number} value @param {boolean} none */
function fillSelect(sel, names, value, none) {
  sel.innerHTML = (none ? '<option value="-1">none</option>' : '<option value="-1">choose…</option>') +
    names.map((n, j) => `<option value="${j}">${escapeHtml(n)}${/^column \d+$/.test(n) ? '' : ` (${j})`}</option>`).join('');
  sel.value = String(value);
}

/** @returns {Mapping} */
function mappingFromDialog() {
  return { x: Number(select('map-x').value), y: Number(select('map-y').value), azimuth: Number(select('map-azimuth').value), time: Number(select('map-time').value) };
}

/** Fills the import dialog from a preview; the parser's own messages for lines it could not read (finishPreview). @param {Preview} p */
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
  /** @type {string[]} */
  const warn = [];
  if (p.needsConfirm)
    warn.push(`This file has no header: check which columns hold x, y${m.azimuth >= 0 ? ', the azimuth' : ''} and the time. ` +
      'The choice below is a guess from the values (a column that only counts up is not x or y; without an azimuth column every row goes to the current azimuth).');
  const seen = imported.get(state.session)?.get(fileKey(p.file));
  if (seen) warn.push(`This file (same name, size and date) was already imported into this session at ${seen}: importing it again appends its samples twice.`);
  const budget = state.session.options.maxTotalSamples - state.session.totalSamples;
  if (estimate > budget) warn.push(`The session can take ${plural(Math.max(0, budget), 'more sample')} (its caps: ${plural(state.session.options.maxSamplesPerAzimuth, 'sample')} per azimuth, ${plural(state.session.options.maxTotalSamples, 'sample')} in all): after reading the file the page shows per azimuth what fits and offers to decimate evenly instead of cutting.`);
  fillSelect(select('map-x'), p.names, m.x, false);
  fillSelect(select('map-y'), p.names, m.y, false);
  fillSelect(select('map-azimuth'), p.names, m.azimuth, true);
  fillSelect(select('map-time'), p.names, m.time, true);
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
  const role = (/** @type {number} */ j) => [m.x === j && 'x', m.y === j && 'y', m.azimuth === j && 'azimuth', m.time === j && 'time'].filter(Boolean).join(', ');
  const t = table('import-preview');
  $within(t, 'thead').innerHTML = `<tr><th scope="col">line</th>${p.names.map((n, j) => `<th scope="col" class="${role(j) ? 'used' : ''}">${escapeHtml(n)}${role(j) ? ` → ${role(j)}` : ''}</th>`).join('')}</tr>`;
  const bad = new Set(p.info.rejected.map((r) => r.line));
  t.tBodies[0].innerHTML = p.rows.map((r) => `<tr><th scope="row">${r.line}</th>${p.names.map((_, j) =>
    `<td class="${bad.has(r.line) ? 'bad' : role(j) ? 'used' : ''}">${escapeHtml(r.fields[j] ?? '')}</td>`).join('')}</tr>`).join('');
  finishPreview(p, m, parsed, estimate);
}

/**
 * Raw: and key-value lines: the fields are named inside each line, so the
 * table shows each line and what the parser read from it.
 * @param {Preview} p @param {Mapping} m
 */
function showParsedTable(p, m) {
  const b = p.batch;
  const t = table('import-preview');
  const lab = p.labels;
  const hasAz = m.azimuth >= 0;
  $within(t, 'thead').innerHTML = `<tr><th scope="col">line</th><th scope="col">text</th><th scope="col" class="used">x (${escapeHtml(p.names[m.x] ?? '?')})</th><th scope="col" class="used">y (${escapeHtml(p.names[m.y] ?? '?')})</th>` +
    `${hasAz ? `<th scope="col" class="used">azimuth (${escapeHtml(p.names[m.azimuth])})</th>` : ''}${m.time >= 0 ? `<th scope="col" class="used">time (${escapeHtml(p.names[m.time])})</th>` : ''}</tr>`;
  /** @type {string[]} */
  const rows = [];
  for (let i = 0; i < Math.min(b.count, 8); i++) {
    const text = p.lines[b.line[i] - 1] ?? '';
    const az = hasAz ? (b.label && b.label[i] >= 0 ? lab[b.label[i]] : b.azimuthDeg[i]) : null;
    rows.push(`<tr><th scope="row">${b.line[i]}</th><td class="text">${escapeHtml(text.length > 60 ? `${text.slice(0, 60)}…` : text)}</td><td class="used">${b.x[i]}</td><td class="used">${b.y[i]}</td>` +
      `${hasAz ? `<td class="used">${escapeHtml(String(az))}</td>` : ''}${m.time >= 0 ? `<td class="used">${b.t[i]}</td>` : ''}</tr>`);
  }
  t.tBodies[0].innerHTML = rows.join('');
  const parsed = b.count;
  const estimate = p.whole ? parsed : Math.round((parsed / Math.max(1, p.previewBytes)) * p.file.size);
  finishPreview(p, m, parsed, estimate);
}

/** @param {Preview} p @param {Mapping} m @param {number} parsed @param {number} estimate */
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
  button('import-confirm').disabled = !ok;
  $('import-confirm').textContent = ok ? `Import ${p.whole ? '' : 'about '}${plural(estimate, 'sample')}` : 'Import';
}

/** @param {File} file */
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
    dialog('import-dialog').showModal();
    (p.needsConfirm ? $('map-x') : button('import-confirm').disabled ? $('import-cancel') : $('import-confirm')).focus();
  } catch (e) {
    report('error', `Could not read ${file.name}: ${messageOf(e)}`);
  }
}

export async function remap() {
  const m = mappingFromDialog();
  const shown = shownPreview();
  const p = await previewFile(state.magcal, shown.file, { parser: parserOptions(form), mapping: m, names: shown.format === 'csv' ? [] : shown.header });
  // (the preview shown when the new one arrives: as before, read after the await)
  showPreview({ ...p, needsConfirm: shownPreview().needsConfirm });
}

export function closeImportDialog() {
  dialog('import-dialog').close();
  $('import-button').focus();
}

/**
 * The session azimuth of every parsed sample, or the reason there is none (splitting into turns, placing labels).
 * @param {ParsedFile} r @param {Mapping} m @param {Preview} p @param {AppSession} target @param {boolean} split
 * @returns {Targets}
 */
function targetsOf(r, m, p, target, split) {
  const c = r.columns;
  const n = r.samples;
  if (split) {
    // The core's turn splitter (the CLI's --sets turns): one set per complete turn.
    const sets = state.magcal.splitTurns({ count: n, x: c.x, y: c.y, line: c.line });
    // splitTurns() names every set ("turn 1", ...).
    const names = sets.map((s) => s.label ?? '');
    const place = placeSets(names, target.azimuthsDeg);
    if (place.error) return { error: place.error };
    // Each sample found again by its line number (lines increase through the file).
    const find = (/** @type {number} */ line) => {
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
    return { az, names, place, outside: n - inTurns };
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

/**
 * Asks what to do when the file brings more than the caps take: decimate evenly, keep the first, or cancel.
 * @param {Plan} plan @param {string} name @param {{maxSamplesPerAzimuth: number, maxTotalSamples: number}} caps
 * @returns {Promise<How>}
 */
function askFit(plan, name, caps) {
  const d = dialog('fit-dialog');
  $('fit-text').textContent = `${name} brings ${plural(plan.kept + plan.dropped, 'sample')}; the session takes ${plural(caps.maxSamplesPerAzimuth, 'sample')} per azimuth and ${plural(caps.maxTotalSamples, 'sample')} in all, ` +
    `so ${plural(plan.kept, 'sample')} fit and ${plural(plan.dropped, 'sample')} would not.`;
  table('fit-table').tBodies[0].innerHTML = plan.rows.map((r) => `<tr data-az="${r.az}"><th scope="row">${r.az}°</th><td>${num(r.n)}</td><td>${num(r.keep)}</td><td>${num(r.n - r.keep)}</td>` +
    `<td>${r.keep < r.n && r.keep > 0 ? `every ${(r.n / r.keep).toFixed(2)}th` : r.keep === 0 ? 'none fit' : 'all'}</td></tr>`).join('');
  d.showModal();
  $('fit-decimate').focus();
  return new Promise((resolve) => {
    const done = (/** @type {How} */ v) => () => { d.close(); resolve(v); };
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
 * @param {Float64Array} azs @param {number} n
 */
async function setIndex(azs, n) {
  const setOf = new Int32Array(n).fill(-1);
  /** @type {Map<number, number>} */
  const index = new Map();
  /** @type {number[]} */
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

/**
 * Which samples are kept (mask[i] = 1): per azimuth all, the first `keep`, or `keep` spread evenly.
 * @param {Int32Array} setOf @param {Map<number, number>} index @param {Plan} plan @param {How} how @param {number} n
 */
async function keptMask(setOf, index, plan, how, n) {
  const rowOf = [...index].map(([az]) => {
    const row = plan.rows.find((x) => x.az === az);
    if (!row) throw new Error(`import: no plan for ${az}°`); // (the plan has a row per azimuth of the index)
    return row;
  });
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

/**
 * The kept samples' columns (x, y, t, azimuth).
 * @param {ParsedFile} r @param {Uint8Array} mask @param {number} kept @param {Float64Array} az @param {boolean} useT
 * @returns {Promise<KeptColumns>}
 */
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
 * @param {AppSession} target @param {KeptColumns} cols @param {number} kept @param {boolean} useT
 * @param {() => boolean} stopped @param {(j: number) => void} progress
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
        added += Number(thrown(e).details?.accepted ?? 0);
        addError = messageOf(e);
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

/** After the samples are in: each azimuth refitted, its coverage measured and its bounding box made, one per task. @param {AppSession} target */
async function measureImported(target) {
  for (const a of target.azimuthsDeg) {
    const set = target.set(a);
    if (set.count >= 6) set.refit();
    set.coverageAt = -1;
    target.updateCoverage(set, true);
    updateBounds(set);
    await yieldToPage();
  }
}

/** Parses the confirmed file in a worker, then adds its samples in slices (the page keeps responding). */
export async function runImport() {
  const p = shownPreview();
  const m = mappingFromDialog();
  const split = m.azimuth < 0 && checked('import-split');
  const replace = checked('import-mode-replace');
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
  const bar = $as('import-progress', HTMLProgressElement);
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
  let r = /** @type {ImportResult | undefined} */ (undefined);
  let added = 0;
  let addError = '';
  let outcome = /** @type {Outcome | null} */ (null);
  try {
    r = await job.promise;
    performance.mark('import:parsed');
    if (!r.cancelled && !stop && !r.error) {
      const where = targetsOf(r, m, p, target, split);
      if (where.error !== undefined) {
        r = { ...r, error: where.error };
        throw Object.assign(new Error(where.error), { placed: true });
      }
      const n = r.samples;
      const { setOf, index, counts } = await setIndex(where.az, n);
      const incoming = new Map([...index].map(([az, k]) => [az, counts[k]]));
      await yieldToPage();
      const caps = target.options;
      const plan = fitPlan(incoming, (a) => target.sets.get(a)?.count ?? 0, caps, target.totalSamples);
      let how = /** @type {How} */ ('all');
      if (plan.cut) {
        run.hidden = true;
        how = await askFit(plan, p.file.name, caps);
        run.hidden = false;
        if (how === 'cancel') stop = true;
      }
      outcome = { plan, how, where, split };
      if (!stop && where.names && where.place) holdLabels(target, where.names, where.place.azimuths);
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
    if (!(e instanceof Error && 'placed' in e) || !r) r = { error: messageOf(e), rejected: [], rejectedCount: 0 };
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
      imported.get(target)?.set(fileKey(p.file), new Date().toLocaleTimeString());
    }
    if (replace && added > 0) replaceSession(target, `Imported ${name} into a new session; the previous one can be brought back.`);
    else if (replace) target.close();
    reportImport(name, r, added, addError, stop, m, target, outcome);
  }
  schedule();
  $('import-button').focus();
}

/**
 * The import's outcome with the parser's own messages and, per azimuth, what was kept and what was not: nothing dropped silently.
 * @param {string} name @param {ImportResult} r @param {number} added @param {string} addError @param {boolean} stopped
 * @param {Mapping} m @param {AppSession} target @param {Outcome | null} outcome
 */
function reportImport(name, r, added, addError, stopped, m, target, outcome) {
  const parts = [];
  const where = outcome?.where?.names ? `at ${outcome.where.names.length} azimuths (${outcome.split ? 'split into turns' : 'labels'}, placed ${outcome.where.place?.rule})`
    : m.azimuth >= 0 ? 'at the azimuths of its rows' : `at ${target.currentAzimuthDeg}°`;
  parts.push(added ? `Imported ${plural(added, 'sample')} from ${name} ${where}` : `Nothing imported from ${name}`);
  if (stopped) parts.push('(cancelled part-way: the samples added so far are kept)');
  /** @type {string[]} */
  const lines = [];
  if (r.error) lines.push(`The parser stopped: ${r.error}`);
  const plan = outcome?.plan;
  const dropped = plan ? plan.dropped : 0;
  if (plan?.cut && outcome?.how !== 'cancel')
    lines.push(`${plural(dropped, 'sample')} of ${num(plan.kept + plan.dropped)} did not fit under the session's caps (${num(target.options.maxSamplesPerAzimuth)} per azimuth, ${num(target.options.maxTotalSamples)} in all) and were left out, ` +
      `${outcome?.how === 'decimate' ? 'evenly spread (decimated)' : 'the last ones at each azimuth'}: ${plan.rows.filter((x) => x.keep < x.n).map((x) => `${x.az}° kept ${num(x.keep)} of ${num(x.n)}`).join(', ')}.`);
  if (outcome?.where?.outside) lines.push(`${plural(outcome.where.outside, 'sample')} outside a complete turn (before the first or after the last) ${outcome.where.outside === 1 ? 'was' : 'were'} not imported.`);
  if (r.capMessage) lines.push(`The file holds more than the page reads at once (${num(PARSE_CEILING)} samples; parser: ${r.capMessage}); ${plural(r.linesNotRead, 'more line')} of the file ${r.linesNotRead === 1 ? 'was' : 'were'} not imported.`);
  if (addError) lines.push(`Not all samples were added: ${addError}.`);
  if (r.rejectedCount) lines.push(`${plural(r.rejectedCount, 'line')} could not be read and ${r.rejectedCount === 1 ? 'was' : 'were'} skipped.`);
  const kind = added === 0 ? 'error' : lines.length ? 'warn' : 'ok';
  const first = r.rejected?.[0];
  report(kind, `${parts.join(' ')}.${lines.length ? ` ${lines[0]}` : ''}${!added && first && !r.error ? ` Line ${first.line}: ${first.message}` : ''}`, kind === 'error' ? 'import-failed' : 'imported');
  const list = (r.rejected ?? []).slice(0, 10).map((x) => `<li>line ${x.line}: ${escapeHtml(x.message)}</li>`).join('');
  const perAz = plan && added ? `<table class="preview kept" id="import-kept"><caption>Per azimuth</caption><thead><tr><th scope="col">azimuth</th><th scope="col">in the file</th><th scope="col">kept</th><th scope="col">left out</th></tr></thead><tbody>` +
    plan.rows.map((x) => { const k = outcome?.how === 'all' || outcome?.how === 'decimate' || outcome?.how === 'first' ? x.keep : 0; return `<tr data-az="${x.az}" data-n="${x.n}" data-kept="${k}"><th scope="row">${x.az}°</th><td>${num(x.n)}</td><td>${num(k)}</td><td>${num(x.n - k)}</td></tr>`; }).join('') + '</tbody></table>' : '';
  $('import-report').innerHTML = (lines.length > 1 || r.rejectedCount || perAz)
    ? `<details${added && !plan?.cut ? '' : ' open'}><summary>What was kept from ${escapeHtml(name)} and what was left out</summary>${perAz}${lines.map((l) => `<p>${escapeHtml(l)}</p>`).join('')}` +
      (list ? `<ul>${list}</ul>${r.rejectedCount > 10 ? `<p>… and ${plural(r.rejectedCount - 10, 'more line')} (${r.rejected.length < r.rejectedCount ? 'not all kept in detail' : 'same kinds'}).</p>` : ''}` : '') + '</details>'
    : '';
}

export const cancelImport = () => state.importJob?.cancel();
