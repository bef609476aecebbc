// The live raw readout of a serial capture: the device's last lines, the
// values the parser read from the last sample, the sample rate, and, for a
// stream without a header, the columns the user must confirm before any
// sample goes into the session (the core's positional rule reads a
// "t,x,y" line as azimuth,x,y). It also watches for what would make the
// capture silently wrong: an azimuth column that counts like a time, lines
// that are mostly unreadable (a wrong baud rate), a complete set that keeps
// growing.
import { guessColumns, fieldsOf } from './importer.js';
import { $, $as, state, sourceForm } from './page.js';
import { plural, messageOf } from './text.js';
import { report } from './status.js';

/** @typedef {import('../index.d.ts').ParsedBatch} ParsedBatch */
/**
 * What the readout reads of a capture beyond capture.d.ts: the parser's last
 * batch and the parser itself (src/capture/feed.js keeps both).
 * @typedef {{ lastBatch: ParsedBatch | null, parser: import('../index.d.ts').StreamParser }} CaptureInternals
 */
/** @typedef {import('../capture.d.ts').StreamCapture & CaptureInternals} WatchedCapture */
/** [time (ms), samples recorded] of the recent data events. @typedef {[number, number][]} Times */

const select = (/** @type {string} */ id) => $as(id, HTMLSelectElement);

const TAIL_LINES = 8;
/** Distinct azimuths one capture may bring before its azimuth column is suspect. */
const MAX_AZIMUTHS = 16;

/** A column that looks like a time stamp or a counter: rising in at least 90 % of steps, many distinct values. @param {number[]} values */
export function countsLikeTime(values) {
  const v = values.filter(Number.isFinite);
  if (v.length < 10) return false;
  let up = 0;
  for (let i = 1; i < v.length; i++) if (v[i] > v[i - 1]) up++;
  return up >= 0.9 * (v.length - 1) && new Set(v).size > v.length / 2;
}

/**
 * Watches one capture and fills the readout panel.
 * @param {WatchedCapture} capture @param {number} baudRate
 */
export function watchCapture(capture, baudRate) {
  const panel = $('raw-readout');
  panel.hidden = false;
  $('readout-columns').hidden = true;
  const decoder = new TextDecoder();
  let text = '';
  /** The device's last complete lines (raw), newest last. */
  /** @type {string[]} */
  let lines = [];
  let linesSeen = 0;
  /** @type {Times} */
  const times = [];
  /** @type {Set<number>} */
  const azimuths = new Set();
  let azWarned = false;
  let baudWarned = false;
  /** @type {ParsedBatch | null} */
  let last = null;
  const origPush = capture.push.bind(capture);
  // The bytes as they arrive, before the parser: what the device printed.
  capture.push = (chunk) => {
    text += typeof chunk === 'string' ? chunk : decoder.decode(chunk, { stream: true });
    const parts = text.split('\n');
    text = parts.pop() ?? '';
    if (text.length > 4096) text = text.slice(-4096);
    if (parts.length) {
      linesSeen += parts.length;
      lines = lines.concat(parts.map((l) => l.replace(/\r$/, ''))).slice(-400);
    }
    origPush(chunk);
    draw();
  };
  capture.addEventListener('data', (e) => {
    const now = performance.now();
    times.push([now, e.detail.samples]);
    while (times.length > 2 && now - times[0][0] > 3000) times.shift();
    last = capture.lastBatch;
    checkAzimuths();
    draw();
  });
  capture.addEventListener('rejected', () => { baudWarned ||= warnBaud(capture, lines, baudRate); });
  watchGrowth(capture, state.session);
  capture.addEventListener('columns', (e) => askColumns(e.detail));
  capture.addEventListener('held', () => draw());
  capture.addEventListener('paused', () => {
    last = capture.lastBatch;
    draw();
  });

  function checkAzimuths() {
    const b = capture.lastBatch;
    if (!b?.azimuthDeg || azWarned) return;
    for (let i = 0; i < b.count && azimuths.size <= MAX_AZIMUTHS; i++) if (Number.isFinite(b.azimuthDeg[i])) azimuths.add(b.azimuthDeg[i]);
    if (azimuths.size > MAX_AZIMUTHS || countsLikeTime(Array.from(b.azimuthDeg))) {
      azWarned = true;
      report('error', `The azimuth column gave ${azimuths.size > MAX_AZIMUTHS ? `more than ${MAX_AZIMUTHS} different azimuths` : 'values that only count up'} (last ${b.azimuthDeg[b.count - 1]}): it looks like a time or a counter, not a heading. ` +
        'Disconnect, set the columns (x, y, time) in the Source form and connect again; Undo or Redo the azimuths it filled.', 'suspect-azimuth');
    }
  }

  /** @param {{ delimiter: string, fields: number }} info */
  function askColumns(info) {
    showColumnChoice(lines, info);
    checkChoice();
    draw();
  }

  function draw() {
    const held = capture.holding;
    const shown = lines.slice(-TAIL_LINES);
    $('readout-lines').textContent = shown.length ? shown.join('\n') : '(nothing yet)';
    const r = rateOf(times);
    $('readout-values').textContent = valuesLine(capture, last, linesSeen, r);
    $('raw-readout').dataset.rate = r === null ? '' : r.toFixed(1);
    $('raw-readout').dataset.holding = String(held);
  }

  /** Flags an azimuth choice whose values count up like a time. */
  function checkChoice() {
    const az = Number(select('col-azimuth').value);
    const rows = lines.filter((l) => l.trim() && !l.trim().startsWith('#')).slice(-200).map((l) => fieldsOf(l, capture.columnsInfo().delimiter));
    const bad = az >= 0 && countsLikeTime(rows.map((r) => Number(r[az])));
    const same = new Set(['col-x', 'col-y'].map((id) => select(id).value)).size < 2;
    $('columns-warning').textContent = same ? 'x and y must be two different columns.'
      : bad ? `Column ${az} counts up like a time or a counter (${rows.slice(-3).map((r) => r[az]).join(', ')}…): it is not an azimuth. Choose "none" to record every sample at the current azimuth.` : '';
    $as('columns-use', HTMLButtonElement).disabled = same;
    return !same;
  }
  $('col-azimuth').onchange = checkChoice;
  $('col-x').onchange = checkChoice;
  $('col-y').onchange = checkChoice;
  $('columns-use').onclick = () => {
    if (checkChoice() && useColumns(capture)) draw();
  };
  draw();
  return { draw };
}

/**
 * A set that keeps growing after its turn was complete may be taking
 * samples from the next heading: counted from the completion on, and
 * called out once per azimuth.
 * @param {WatchedCapture} capture @param {import('./session-internals').AppSession} session
 */
function watchGrowth(capture, session) {
  /** @type {Map<number, number>} */
  const completeAt = new Map();
  /** @type {Set<number>} */
  const grown = new Set();
  const onTurn = (/** @type {import('../capture.d.ts').CaptureSessionEventMap['turn']} */ e) => { if (!completeAt.has(e.detail.azimuthDeg)) completeAt.set(e.detail.azimuthDeg, session.set(e.detail.azimuthDeg).count); };
  session.addEventListener('turn', onTurn);
  capture.done.then(() => session.removeEventListener('turn', onTurn));
  capture.addEventListener('data', () => {
    const az = session.currentAzimuthDeg;
    // Until the current set's turn is seen, look for it after every chunk
    // (the session's own check waits 25 samples and 100 ms: a loaded page
    // saw it 60 samples late and counted those as the turn's).
    if (!completeAt.has(az) && session.sets.has(az) && session.set(az).count > 0) session.updateCoverage(session.set(az), true);
    const at = completeAt.get(az);
    if (at === undefined || grown.has(az)) return;
    const extra = session.set(az).count - at;
    if (extra > Math.max(20, at / 4)) {
      grown.add(az);
      report('warn', `${az}° had a complete turn at ${plural(at, 'sample')} and has gained ${plural(extra, 'sample')} since: if the carrier is at another heading now, press N for the next azimuth, or Redo ${az}° to capture it again.`, 'grown');
    }
  });
}

/**
 * The column choice for a header-less stream, guessed from its last lines, shown with the reason nothing is recorded yet.
 * @param {string[]} lines @param {{ delimiter: string, fields: number }} info
 */
function showColumnChoice(lines, info) {
  const rows = lines.filter((l) => l.trim() && !l.trim().startsWith('#')).slice(-200).map((l) => fieldsOf(l, info.delimiter));
  const ncols = info.fields || Math.max(0, ...rows.map((r) => r.length));
  const guess = guessColumns(rows, ncols);
  const opts = (/** @type {boolean} */ none) => (none ? '<option value="-1">none</option>' : '') + Array.from({ length: ncols }, (_, j) => `<option value="${j}">column ${j}</option>`).join('');
  for (const [id, none] of /** @type {[string, boolean][]} */ ([['col-x', false], ['col-y', false], ['col-azimuth', true], ['col-time', true]])) select(id).innerHTML = opts(none);
  select('col-x').value = String(Math.max(0, guess.x));
  select('col-y').value = String(Math.max(0, guess.y));
  select('col-azimuth').value = String(guess.azimuth);
  select('col-time').value = String(guess.time);
  $('readout-columns').hidden = false;
  report('warn', `The device sends ${ncols} columns and no header: nothing is recorded until you confirm which columns hold x, y, the azimuth and the time (Device lines, below). ` +
    'Its lines are kept meanwhile and read with the columns you confirm.', 'columns-needed');
}

/**
 * The readout's line: the last sample's values, what is held or paused, the rate.
 * @param {WatchedCapture} capture @param {ParsedBatch | null} b @param {number} linesSeen @param {number | null} r
 */
function valuesLine(capture, b, linesSeen, r) {
  const k = b ? b.count - 1 : -1;
  const vals = b && k >= 0 ? `x ${b.x[k]}, y ${b.y[k]}${b.azimuthDeg && Number.isFinite(b.azimuthDeg[k]) ? `, azimuth ${b.azimuthDeg[k]}°` : ''}${b.t && Number.isFinite(b.t[k]) ? `, time ${b.t[k]}` : ''} (line ${b.line[k]})` : '—';
  if (capture.paused) return `Paused: ${plural(capture.pausedSamples, 'sample')} read since and not recorded (last: ${vals}); ${plural(capture.samples, 'sample')} recorded from this port.`;
  if (capture.holding) return `Waiting for the columns: ${plural(linesSeen, 'line')} received and kept (${Math.round(capture.heldBytes / 1024)} KiB)${capture.heldDropped ? `; the oldest ${Math.round(capture.heldDropped / 1024)} KiB were dropped (waited too long)` : ''}; none recorded yet.`;
  return `Last sample: ${vals}. ${plural(capture.samples, 'sample')} recorded from this port${r !== null ? `, ${r.toFixed(1)} samples/s` : ''}.`;
}

/**
 * Use these columns: the held lines are read with them, and the choice is kept in the Source form for the next connection.
 * @param {WatchedCapture} capture
 */
function useColumns(capture) {
  const c = { x: Number(select('col-x').value), y: Number(select('col-y').value), azimuth: Number(select('col-azimuth').value), time: Number(select('col-time').value) };
  const at = state.session.currentAzimuthDeg;
  let added = 0;
  try {
    added = capture.useColumns(c);
  } catch (e) {
    report('error', `Could not use these columns: ${messageOf(e)}`);
    return false;
  }
  $('readout-columns').hidden = true;
  const form = sourceForm();
  form.xcol.value = String(c.x);
  form.ycol.value = String(c.y);
  form.azcol.value = c.azimuth >= 0 ? String(c.azimuth) : 'none';
  form.tcol.value = c.time >= 0 ? String(c.time) : '';
  report('ok', `Columns confirmed: x = column ${c.x}, y = column ${c.y}, ${c.azimuth >= 0 ? `azimuth = column ${c.azimuth}` : `no azimuth column (samples go to the current azimuth, ${at}°)`}` +
    `${c.time >= 0 ? `, time = column ${c.time}` : ''}; ${plural(added, 'kept sample')} recorded.`, 'columns-confirmed');
  return true;
}

/** Samples per second over the last 3 s of data events, or null. @param {Times} times */
function rateOf(times) {
  if (times.length < 2) return null;
  const [t0, n0] = times[0], [t1, n1] = times[times.length - 1];
  return t1 > t0 ? ((n1 - n0) * 1000) / (t1 - t0) : null;
}

/**
 * Most lines unreadable or the last ones full of control bytes: the baud rate is called into question (once); returns whether it was.
 * @param {WatchedCapture} capture @param {string[]} lines @param {number} baudRate
 */
function warnBaud(capture, lines, baudRate) {
  const rejected = capture.parser.rejectedCount;
  const total = capture.parser.lines;
  const binary = lines.slice(-50).filter((l) => /[\u0000-\u0008\u000e-\u001f\ufffd]/.test(l)).length;
  if (!(total >= 20 && (rejected > total / 2 || binary > 25))) return false;
  report('error', `Connected at ${baudRate} baud, but ${plural(rejected, 'line')} of ${total} could not be read${binary ? ` and ${binary} of the last 50 hold control or invalid bytes` : ''}: ` +
    'is the baud rate right? Disconnect, choose the device\'s baud rate and connect again.', 'unreadable');
  return true;
}
