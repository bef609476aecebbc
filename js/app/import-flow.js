// Importing a recorded file: pick it, see a preview of its first rows with
// the columns chosen (confirmed by the user for a file without a header),
// then the whole file is parsed in a worker (progress, Cancel import) and
// added in slices, with a report of everything that was left out and why.
import { previewFile, guessColumns, parseWholeFile, parserOptionsOf } from './importer.js';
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
/** Files imported into a session (name, size, date), to warn before a second import. */
const imported = new WeakMap();
const fileKey = (f) => `${f.name}|${f.size}|${f.lastModified}`;

function fillSelect(sel, names, value, none) {
  sel.innerHTML = (none ? '<option value="-1">none</option>' : '<option value="-1">choose…</option>') +
    names.map((n, j) => `<option value="${j}">${j + 1}: ${escapeHtml(n)}</option>`).join('');
  sel.value = String(value);
}

function mappingFromDialog() {
  return { x: Number($('map-x').value), y: Number($('map-y').value), azimuth: Number($('map-azimuth').value), time: Number($('map-time').value) };
}

/** Fills the import dialog from a preview. */
function showPreview(p) {
  preview = p;
  const m = p.mapping;
  $('import-title').textContent = `Import ${p.file.name}`;
  const parsed = p.batch.count;
  const perByte = parsed / Math.max(1, p.previewBytes);
  const estimate = p.whole ? parsed : Math.round(perByte * p.file.size);
  $('import-summary').textContent = `${MiB(p.file.size)}; ${p.hasHeader ? `header: ${p.header.join(', ')}` : 'no header line'}; ` +
    `${plural(p.ncols, 'column')} separated by ${p.delimName}. ${p.whole ? 'The whole file' : 'The first part'} reads as ${plural(parsed, 'sample')}` +
    `${p.info.rejectedCount ? ` and ${plural(p.info.rejectedCount, 'unreadable line')}` : ''}${p.whole ? '' : `; about ${plural(estimate, 'sample')} in all`}.`;
  const warn = [];
  if (p.needsConfirm)
    warn.push(`This file has no header: check which columns hold x, y${m.azimuth >= 0 ? ', the azimuth' : ''} and the time. ` +
      'The choice below is a guess from the values (a column that only counts up is not x or y; without an azimuth column every row goes to the current azimuth).');
  const seen = imported.get(state.session)?.get(fileKey(p.file));
  if (seen) warn.push(`This file (same name, size and date) was already imported into this session at ${seen}: importing it again appends its samples twice.`);
  const budget = state.session.options.maxTotalSamples - state.session.totalSamples;
  if (estimate > budget) warn.push(`The session can take ${plural(Math.max(0, budget), 'more sample')} (its cap is ${plural(state.session.options.maxTotalSamples, 'sample')}): the import will stop there and say how much was left out.`);
  $('import-warning').hidden = warn.length === 0;
  $('import-warning').textContent = warn.join(' ');
  fillSelect($('map-x'), p.names, m.x, false);
  fillSelect($('map-y'), p.names, m.y, false);
  fillSelect($('map-azimuth'), p.names, m.azimuth, true);
  fillSelect($('map-time'), p.names, m.time, true);
  // The table: the raw first lines, the chosen columns marked.
  const role = (j) => [m.x === j && 'x', m.y === j && 'y', m.azimuth === j && 'azimuth', m.time === j && 'time'].filter(Boolean).join(', ');
  const table = $('import-preview');
  table.tHead.innerHTML = `<tr><th scope="col">line</th>${p.names.map((n, j) => `<th scope="col" class="${role(j) ? 'used' : ''}">${escapeHtml(n)}${role(j) ? ` → ${role(j)}` : ''}</th>`).join('')}</tr>`;
  const bad = new Set(p.info.rejected.map((r) => r.line));
  table.tBodies[0].innerHTML = p.rows.map((r) => `<tr><th scope="row">${r.line}</th>${p.names.map((_, j) =>
    `<td class="${bad.has(r.line) ? 'bad' : role(j) ? 'used' : ''}">${escapeHtml(r.fields[j] ?? '')}</td>`).join('')}</tr>`).join('');
  // The parser's own messages for lines it could not read.
  const probs = p.info.rejected.slice(0, 6).map((r) => `<li>line ${r.line}: ${escapeHtml(r.message)}</li>`).join('');
  $('import-problems').innerHTML = p.error ? `<p class="status status-error">${escapeHtml(p.error)}</p>`
    : p.info.rejectedCount ? `<p class="status ${parsed ? 'status-warn' : 'status-error'}">${plural(p.info.rejectedCount, 'line')} of the preview could not be read${parsed ? '' : ': nothing would be imported'}:</p><ul>${probs}</ul>` : '';
  const azimuths = m.azimuth >= 0 ? [...new Set(p.batch.azimuthDeg)].filter(Number.isFinite) : [];
  $('import-append-label').textContent = m.azimuth >= 0
    ? `appended to this session, each row at its own azimuth (${azimuths.slice(0, 8).map((a) => `${a}°`).join(', ')}${azimuths.length > 8 ? ', …' : ''})`
    : `appended to this session at the current azimuth, ${state.session.currentAzimuthDeg}°`;
  const ok = m.x >= 0 && m.y >= 0 && m.x !== m.y && parsed > 0;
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
  const p = await previewFile(state.magcal, preview.file, { parser: parserOptions(form), mapping: m });
  showPreview({ ...p, needsConfirm: preview.needsConfirm });
}

export function closeImportDialog() {
  $('import-dialog').close();
  $('import-button').focus();
}

/** Parses the confirmed file in a worker, then adds its samples in slices (the page keeps responding). */
export async function runImport() {
  const p = preview;
  const m = mappingFromDialog();
  const replace = $('import-mode-replace').checked;
  performance.mark('import:confirmed');
  closeImportDialog();
  const session = state.session;
  const target = replace ? freshSession({ azimuthsDeg: session.azimuthsDeg, turnSelection: session.options.turnSelection }) : session;
  if (!replace) stopSources();
  // No autosave while the samples go in (one save at the end).
  if (!replace) stopSaver();
  const budget = target.options.maxTotalSamples - target.totalSamples;
  const run = $('import-run');
  run.hidden = false;
  const label = $('import-progress-label');
  const bar = $('import-progress');
  label.textContent = `Reading ${p.file.name}…`;
  bar.value = 0;
  let stop = false;
  const job = parseWholeFile(state.magcal, p.file, { parser: parserOptionsOf(m, parserOptions(form).delimiter), maxSamples: budget }, (done, total, samples) => {
    bar.value = done / total;
    label.textContent = `Reading ${p.file.name}: ${MiB(done)} of ${MiB(total)}, ${plural(samples, 'sample')}`;
  });
  state.importJob = { cancel: () => { stop = true; job.cancel(); } };
  schedule();
  let r;
  let added = 0;
  let addError = '';
  try {
    r = await job.promise;
    performance.mark('import:parsed');
    if (!r.cancelled && !stop && !r.error) {
      const c = r.columns;
      const useAz = m.azimuth >= 0, useT = m.time >= 0;
      // Bulk mode while adding: the live fit is refitted every 4,096
      // samples instead of after each one, and coverage (O(n) per call) is
      // computed once per azimuth at the end, so no slice blocks the page.
      const o = target.options;
      const keep = { refitEvery: o.refitEvery, coverageIntervalMs: o.coverageIntervalMs };
      o.refitEvery = Math.max(keep.refitEvery, 4096);
      o.coverageIntervalMs = 1e12;
      state.importJob.adding = true;
      const SLICE = 2048;
      let last = performance.now();
      try {
        for (let i = 0; i < r.samples && !stop; i += SLICE) {
          const j = Math.min(r.samples, i + SLICE);
          try {
            added += target.addSamples({ x: c.x.subarray(i, j), y: c.y.subarray(i, j), t: useT ? c.t.subarray(i, j) : undefined, azimuthDeg: useAz ? c.azimuthDeg.subarray(i, j) : undefined });
          } catch (e) {
            added += e.details?.accepted ?? 0;
            addError = e.message;
            break;
          }
          if (performance.now() - last > 10) {
            bar.value = j / r.samples;
            label.textContent = `Adding samples: ${num(j)} of ${num(r.samples)}`;
            await yieldToPage();
            last = performance.now();
          }
        }
      } finally {
        Object.assign(o, keep);
      }
      performance.mark('import:added');
      label.textContent = 'Fitting and measuring coverage…';
      for (const a of target.azimuthsDeg) {
        const set = target.sets.get(a);
        if (set.count >= 6) set.refit();
        set.coverageAt = -1;
        target.updateCoverage(set, true);
        updateBounds(set);
        await yieldToPage();
      }
      performance.mark('import:coverage');
    }
  } catch (e) {
    r = { error: e.message, rejected: [], rejectedCount: 0 };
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
  } else {
    if (added > 0) {
      if (!imported.has(target)) imported.set(target, new Map());
      imported.get(target).set(fileKey(p.file), new Date().toLocaleTimeString());
    }
    if (replace && added > 0) replaceSession(target, `Imported ${name} into a new session; the previous one can be brought back.`);
    else if (replace) target.close();
    reportImport(name, r, added, addError, stop, m, target);
  }
  schedule();
  $('import-button').focus();
}

/** The import's outcome with the parser's own messages: nothing dropped silently. */
function reportImport(name, r, added, addError, stopped, m, target) {
  const parts = [];
  const where = m.azimuth >= 0 ? 'at the azimuths of its rows' : `at ${target.currentAzimuthDeg}°`;
  parts.push(added ? `Imported ${plural(added, 'sample')} from ${name} ${where}` : `Nothing imported from ${name}`);
  if (stopped) parts.push('(cancelled part-way: the samples added so far are kept)');
  const lines = [];
  if (r.error) lines.push(`The parser stopped: ${r.error}`);
  if (r.capMessage) lines.push(`Stopped at the session's cap of ${plural(target.options.maxTotalSamples, 'sample')} (parser: ${r.capMessage}); ${plural(r.linesNotRead, 'more line')} of the file ${r.linesNotRead === 1 ? 'was' : 'were'} not imported.`);
  if (addError) lines.push(`Not all samples were added: ${addError}.`);
  if (r.rejectedCount) lines.push(`${plural(r.rejectedCount, 'line')} could not be read and ${r.rejectedCount === 1 ? 'was' : 'were'} skipped.`);
  const kind = added === 0 ? 'error' : lines.length ? 'warn' : 'ok';
  const first = r.rejected?.[0];
  report(kind, `${parts.join(' ')}.${lines.length ? ` ${lines[0]}` : ''}${!added && first && !r.error ? ` Line ${first.line}: ${first.message}` : ''}`, kind === 'error' ? 'import-failed' : 'imported');
  const list = (r.rejected ?? []).slice(0, 10).map((x) => `<li>line ${x.line}: ${escapeHtml(x.message)}</li>`).join('');
  $('import-report').innerHTML = lines.length > 1 || r.rejectedCount
    ? `<details${added ? '' : ' open'}><summary>What was left out of ${escapeHtml(name)}</summary>${lines.map((l) => `<p>${escapeHtml(l)}</p>`).join('')}` +
      (list ? `<ul>${list}</ul>${r.rejectedCount > 10 ? `<p>… and ${plural(r.rejectedCount - 10, 'more line')} (${r.rejected.length < r.rejectedCount ? 'not all kept in detail' : 'same kinds'}).</p>` : ''}` : '') + '</details>'
    : '';
}

export const cancelImport = () => state.importJob?.cancel();
