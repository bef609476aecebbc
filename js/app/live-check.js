// Live check: after Calibrate, the samples the device keeps sending are
// calibrated with the core's apply() (the wasm, as `magcal apply` does) and
// shown as the calibrated roll (a dial and a trace), the calibrated radius
// against the calibration's output radius, the heading-corrected roll where
// the heading (azimuth) is known and the calibration has an azimuth offset,
// and, with a reference column (an encoder), the live error and the
// deviation card of magcal.verify() (the core's, the function behind
// `magcal verify`). Live samples do not enter the capture session: they go
// to this module through a session-shaped sink of the same stream parser.
import { openSerialCapture } from '../src/capture/index.js';
import { wrapDeg } from '../src/index.web.js';
import { fitAndApply, beforeAfterHtml } from './live-correction.js';
import { messageOf } from './text.js';

/** @typedef {import('../index.d.ts').Magcal} Magcal */
/** @typedef {import('../index.d.ts').Calibration} Calibration */
/** @typedef {import('../index.d.ts').Verification} Verification */
/** The page's Web Serial port (device-send.js). @typedef {import('./device-send.js').SerialPortLink} SerialPortLink */
/** A capture on the page's port. @typedef {import('../capture.d.ts').SerialCapture & {port: SerialPortLink}} LiveCapture */
/** @typedef {import('./session-internals').AppSession} AppSession */
/** The page's element lookup (page.js $). @typedef {(id: string) => HTMLElement} Lookup */
/**
 * What the live check gets from the page (app.js liveEnv).
 * @typedef {{ magcal: Magcal, $: Lookup, getSession: () => AppSession, takePort(): Promise<SerialPortLink | null>,
 *   givePort(port: SerialPortLink): Promise<void>, baudRate: () => number, parser: () => import('../index.d.ts').StreamParserOptions,
 *   calibrationId: () => string, unit?: () => string }} LiveEnv
 */
/** The reference column (name or index; null: none), its scale, the heading (null: unknown). @typedef {{ref: string | number | null, scale: number, heading: number | null}} LiveOptions */
/** @typedef {{x: Ring, y: Ring, roll: Ring, head: Ring, radius: Ring, ref: Ring}} Rings */
/** The radius a good calibration gives here, and what it is. @typedef {{value: number, basis: string}} Expected */
/** A batch of live samples (a ParsedBatch of the sink's parser). @typedef {{x: Float64Array, y: Float64Array, t?: Float64Array}} LiveBatch */

/** Samples kept for the trace and the deviation card (about 40 s at 100 Hz). */
const KEEP = 4096;
const TRACE = 600;
const FONT = 'system-ui, -apple-system, "Segoe UI", sans-serif';

class Ring {
  /** @param {number} n */
  constructor(n) {
    this.a = new Float64Array(n);
    this.n = 0;
    this.i = 0;
  }
  /** @param {number} v */
  push(v) {
    this.a[this.i] = v;
    this.i = (this.i + 1) % this.a.length;
    this.n = Math.min(this.n + 1, this.a.length);
  }
  /** The last k values, oldest first. */
  last(k = this.n) {
    k = Math.min(k, this.n);
    const out = new Float64Array(k);
    for (let j = 0; j < k; j++) out[j] = this.a[(this.i - k + j + this.a.length) % this.a.length];
    return out;
  }
  clear() {
    this.n = this.i = 0;
  }
}

/**
 * The element with this id, of this class (throws naming it otherwise).
 * @template {typeof HTMLElement} C
 * @param {Lookup} $ @param {string} id @param {C} type
 * @returns {InstanceType<C>}
 */
function elementOf($, id, type) {
  const el = $(id);
  if (!(el instanceof type)) throw new Error(`live check: #${id} is not a ${type.name}`);
  return /** @type {InstanceType<C>} */ (el);
}
const inputValue = (/** @type {Lookup} */ $, /** @type {string} */ id) => elementOf($, id, HTMLInputElement).value;

const fmt = (/** @type {number} */ v, /** @type {number} */ d) => (Number.isFinite(v) ? v.toFixed(d) : '—');

/**
 * The live check panel. `env`: {magcal, $, getSession, takePort, givePort,
 * baudRate, parser} — takePort() closes the capture and resolves to its
 * port (or null), givePort(port) starts capturing on it again.
 * @param {LiveEnv} env
 */
export function createLiveCheck(env) {
  const { magcal, $ } = env;
  const rings = { x: new Ring(KEEP), y: new Ring(KEEP), roll: new Ring(KEEP), head: new Ring(KEEP), radius: new Ring(KEEP), ref: new Ring(KEEP) };
  // The running check (its port), the calibration it applies, the form's options.
  let live = /** @type {LiveCapture | null} */ (null), cal = /** @type {Calibration | null} */ (null), opts = /** @type {LiveOptions | null} */ (null);
  // The last deviation card, when it was made, the timer of the one after a burst.
  let card = /** @type {Verification | null} */ (null), lastVerify = 0, trailing = 0;
  let total = 0, expected = { value: NaN, basis: '' };

  /** Calibrates a batch of live samples with the core and keeps them. @param {LiveBatch} batch */
  function take(batch) {
    const n = cal && opts ? keepBatch(magcal, rings, cal, opts, batch) : batch.x.length;
    total += cal ? n : 0;
    if (cal && n) schedule();
    return n;
  }

  const schedule = frameOnce(() => render());

  /** Fits the core's correction on the kept samples, shows the card before and after, and carries on with it. */
  async function applyCorrection() {
    const next = await correctLive(env, rings, cal, opts);
    if (!next) return;
    cal = next;
    updateCard(true);
    render();
  }

  /** verify() over the kept samples that have a reference (at most twice a second). @param {boolean} force */
  function updateCard(force) {
    if (opts?.ref === null || !cal) return;
    const now = performance.now();
    if (!force && now - lastVerify < 500) {
      // The last samples of a burst are counted too: once more when the interval is over.
      clearTimeout(trailing);
      trailing = setTimeout(() => render(), 500 - (now - lastVerify) + 1);
      return;
    }
    lastVerify = now;
    const next = verifyKept(env, rings, cal, opts?.heading ?? null, render);
    if (next !== undefined) card = next;
  }

  function render() {
    if (!rings.roll.n || !opts) return;
    updateCard(false);
    drawLive(env, rings, { total, expected, card, opts, cal });
  }

  async function start() {
    const s = env.getSession();
    const o = startOptions($, s);
    if (!o) return;
    opts = o;
    const port = await env.takePort();
    if (!port) return say($, 'Connect the serial port first (Connect serial): the live check reads the device.', 'error');
    cal = /** @type {Calibration} */ (s.calibration); // (startOptions() checked there is one)
    expected = expectedRadius(magcal, cal, s, o.heading);
    for (const r of Object.values(rings)) r.clear();
    total = 0;
    card = null;
    $('live-correction').innerHTML = '';
    try {
      live = await openLive(env, port, s, o, take);
    } catch (e) {
      say($, `Could not open the port: ${messageOf(e)}`, 'error');
      return env.givePort(port);
    }
    // (live.port is this port: openSerialCapture() keeps it.)
    live.done.then((d) => {
      if (d.reason === 'error') say($, `The port was lost (${messageOf(d.error)}); ${total} live samples checked.`, 'error');
    });
    showRunning($, true);
    say($, `Live check running on calibration ${env.calibrationId()}: turn the carrier.`, 'ok');
  }

  /** Stops the live check; resolves to its port (still closed) or null. */
  async function stop({ resume = true } = {}) {
    if (!live) return null;
    const l = live;
    live = null;
    await l.close();
    updateCard(true);
    render();
    showRunning($, false);
    say($, `Live check stopped after ${total} samples.`, 'ok');
    if (resume) await env.givePort(l.port);
    return l.port;
  }

  wirePanel($, rings, { render, start, stop, applyCorrection });
  return {
    start, stop,
    get running() { return !!live; },
    /** The last k calibrated rolls, and their references, for tests and exports. */
    recent: (/** @type {number} */ k) => ({ roll: [...rings.roll.last(k)], ref: [...rings.ref.last(k)], radius: [...rings.radius.last(k)], head: [...rings.head.last(k)], total }),
    card: () => card,
  };
}

/** Calls `fn` in the next animation frame, once however often asked before it. @param {() => void} fn */
function frameOnce(fn) {
  let queued = false;
  return () => {
    if (queued) return;
    queued = true;
    requestAnimationFrame(() => {
      queued = false;
      fn();
    });
  };
}

/**
 * The options to start with, or null (and the reason in the status) when there is no calibration or the form is wrong.
 * @param {Lookup} $ @param {AppSession} s
 * @returns {LiveOptions | null}
 */
function startOptions($, s) {
  if (!s.calibration) return say($, 'Calibrate first (C): the live check applies that calibration.', 'error'), null;
  try {
    return readOptions($);
  } catch (e) {
    return say($, messageOf(e), 'error'), null;
  }
}

/**
 * The readouts, the dial, the trace and the deviation card (with the correction offered when there is none yet).
 * @param {LiveEnv} env @param {Rings} rings
 * @param {{total: number, expected: Expected, card: Verification | null, opts: LiveOptions, cal: Calibration | null}} now
 */
function drawLive(env, rings, { total, expected, card, opts, cal }) {
  const { $ } = env;
  const { roll, ref, offset } = showValues($, rings, { total, expected, card, heading: opts.heading, unit: env.unit?.() ?? 'counts' });
  drawDial(elementOf($, 'live-dial', HTMLCanvasElement), roll, Number.isFinite(ref) ? ref + offset : NaN);
  drawTrace(elementOf($, 'live-trace', HTMLCanvasElement), rings.roll.last(TRACE), rings.ref.last(TRACE).map((r) => r + offset));
  const box = $('live-card');
  $('live-correct').hidden = !(card?.coefficients && cal && !cal.correction);
  if (card) Object.assign(box.dataset, { rms: String(card.overall.rmsDeg), samples: String(card.samples) });
  box.innerHTML = cardHtml(card, opts?.ref === null);
}

/** A line in the live check's status. @param {Lookup} $ @param {string} text @param {'ok' | 'warn' | 'error'} [kind] */
function say($, text, kind = 'ok') {
  const el = $('live-status');
  el.textContent = text;
  el.className = `status status-${kind}`;
}

/** Start or Stop shown, and the panel marked running or not. @param {Lookup} $ @param {boolean} running */
function showRunning($, running) {
  $('live-start').hidden = running;
  $('live-stop').hidden = !running;
  $('live-panel').dataset.running = String(running);
}

/**
 * The empty dial and trace (sized in device pixels and kept so: sharp on a
 * 2x screen), redrawn on resize; the panel's buttons.
 * @param {Lookup} $ @param {Rings} rings
 * @param {{render: () => void, start: () => Promise<void>, stop: () => Promise<unknown>, applyCorrection: () => Promise<void>}} actions
 */
function wirePanel($, rings, { render, start, stop, applyCorrection }) {
  const idle = () => {
    if (rings.roll.n) return render();
    drawDial(elementOf($, 'live-dial', HTMLCanvasElement), NaN, NaN);
    drawTrace(elementOf($, 'live-trace', HTMLCanvasElement), new Float64Array(0), new Float64Array(0));
  };
  new ResizeObserver(() => requestAnimationFrame(idle)).observe($('live-dial'));
  idle();
  $('live-start').addEventListener('click', () => start());
  $('live-stop').addEventListener('click', () => stop());
  $('live-correct').addEventListener('click', () => applyCorrection());
}

/**
 * The deviation card of the kept samples with a reference (the core's
 * verify()); undefined when there is nothing new to show: too few samples,
 * or the on-demand module still loading (`render` runs once it is there).
 * @param {LiveEnv} env @param {Rings} rings @param {Calibration} cal @param {number | null} heading @param {() => void} render
 * @returns {Verification | null | undefined}
 */
function verifyKept(env, rings, cal, heading, render) {
  const kept = referencedSamples(rings);
  if (!kept) return undefined;
  const { magcal, $ } = env;
  if (!magcal.simulatorLoaded) {
    magcal.loadSimulator().then(() => render(), (e) => say($, `Deviation card: ${messageOf(e)}`, 'warn'));
    return undefined;
  }
  try {
    return magcal.verify(cal, kept.samples, kept.reference, { headingDeg: heading ?? undefined, bins: 12 });
  } catch (e) {
    say($, `Deviation card: ${messageOf(e)}`, 'warn');
    return null;
  }
}

/**
 * Fits the core's correction on the kept samples and shows the card before and after; resolves to the corrected calibration, or null.
 * @param {LiveEnv} env @param {Rings} rings @param {Calibration | null} cal @param {LiveOptions | null} opts (set whenever cal is)
 * @returns {Promise<Calibration | null>}
 */
async function correctLive(env, rings, cal, opts) {
  const { $ } = env;
  const kept = referencedSamples(rings);
  if (!kept || !cal || !opts) return say($, 'The correction needs live samples with a reference.', 'error'), null;
  try {
    const r = await fitAndApply(env.magcal, env.getSession(), kept.samples, kept.reference, opts.heading);
    $('live-correction').innerHTML = beforeAfterHtml(r.verification);
    $('live-correct').hidden = true;
    say($, `Correction of order ${r.calibration.correction?.order} applied: the calibration carries it (saved, and in the JSON, schema version 2). Send to device sends it in protocol version 2 (a version-1 device gets K, b and the azimuth offset, and the page says the correction stays here).`, 'ok');
    return r.calibration;
  } catch (e) {
    say($, `The correction: ${messageOf(e)}`, 'error');
    return null;
  }
}

/**
 * Calibrates a batch with the core (and at the heading, when known) and keeps it in the rings; returns its size.
 * @param {Magcal} magcal @param {Rings} rings @param {Calibration} cal @param {LiveOptions} opts @param {LiveBatch} batch
 */
function keepBatch(magcal, rings, cal, opts, batch) {
  const n = batch.x.length;
  if (!n) return 0;
  const a = magcal.apply(cal, batch.x, batch.y);
  const h = opts.heading !== null && cal.azimuthOffset ? magcal.apply(cal, batch.x, batch.y, { headingDeg: opts.heading }) : null;
  for (let i = 0; i < n; i++) {
    rings.x.push(batch.x[i]);
    rings.y.push(batch.y[i]);
    rings.roll.push(a.rollDeg[i]);
    const hx = h ? h.x[i] : a.x[i], hy = h ? h.y[i] : a.y[i];
    rings.head.push(h ? h.rollDeg[i] : NaN);
    rings.radius.push(Math.hypot(hx, hy));
    rings.ref.push(opts.ref !== null && batch.t ? opts.scale * batch.t[i] : NaN);
  }
  return n;
}

/** The kept samples that have a reference ({samples: {x, y}, reference}), or null under two. @param {Rings} rings */
function referencedSamples(rings) {
  const ref = rings.ref.last();
  const x = rings.x.last(), y = rings.y.last();
  /** @type {number[]} */
  const keep = [];
  for (let i = 0; i < ref.length; i++) if (Number.isFinite(ref[i])) keep.push(i);
  if (keep.length < 2) return null;
  const pick = (/** @type {Float64Array} */ c) => Float64Array.from(keep, (i) => c[i]);
  return { samples: { x: pick(x), y: pick(y) }, reference: pick(ref) };
}

/**
 * Reads the device on `port` into `take` through a session-shaped sink of
 * the stream parser. With a reference column the device prints a header
 * naming it (or the columns are indices); without one, the capture's
 * header is reused.
 * @param {LiveEnv} env @param {SerialPortLink} port @param {AppSession} s @param {LiveOptions} opts @param {(batch: LiveBatch) => number} take
 * @returns {Promise<LiveCapture>}
 */
function openLive(env, port, s, opts, take) {
  const sink = {
    magcal: env.magcal, sourceFormat: opts.ref === null ? s.sourceFormat : null,
    /** @param {import('../capture.d.ts').SourceFormat | null} f */
    setSourceFormat(f) { this.sourceFormat = f; }, addSamples: take, flushCoverage() {},
  };
  const parser = { ...env.parser() };
  if (opts.ref !== null) parser.time = opts.ref;
  // The sink is the part of a session a capture feeds (src/capture/feed.js), not a CaptureSession.
  const session = /** @type {import('../capture.d.ts').CaptureSession} */ (/** @type {unknown} */ (sink));
  // (capture.port is the port it was opened on)
  return /** @type {Promise<LiveCapture>} */ (openSerialCapture(port, { session, baudRate: env.baudRate(), parser }));
}

/** The check's options from the form: the reference column (name or index), its scale, the heading. @param {Lookup} $ @returns {LiveOptions} */
function readOptions($) {
  const ref = inputValue($, 'live-ref').trim();
  const scaleText = inputValue($, 'live-ref-scale'), headingText = inputValue($, 'live-heading');
  const scale = scaleText.trim() === '' ? 1 : Number(scaleText);
  const heading = headingText.trim() === '' ? null : Number(headingText);
  if (!Number.isFinite(scale) || scale === 0) throw new Error(`reference scale must be a finite non-zero number, got '${scaleText}'`);
  if (heading !== null && !Number.isFinite(heading)) throw new Error(`heading must be a number of degrees, got '${headingText}'`);
  return { ref: ref === '' ? null : /^\d+$/.test(ref) ? Number(ref) : ref, scale, heading };
}

/**
 * The radius a good calibration gives here: the horizontal field differs
 * with the azimuth, so at a known heading that was captured, the mean
 * calibrated radius of that azimuth's samples; otherwise the output
 * radius (the mean over the azimuths).
 * @param {Magcal} magcal @param {Calibration} cal @param {AppSession} s @param {number | null} heading
 * @returns {Expected}
 */
function expectedRadius(magcal, cal, s, heading) {
  const set = heading !== null ? s.sets.get(heading) : null;
  if (heading !== null && set && set.count > 0) {
    const d = s.samples(heading);
    const a = magcal.apply(cal, d.x, d.y, cal.azimuthOffset ? { headingDeg: heading } : undefined);
    let sum = 0;
    for (let i = 0; i < a.x.length; i++) sum += Math.hypot(a.x[i], a.y[i]);
    return { value: sum / a.x.length, basis: `as captured at ${heading}°` };
  }
  const report = 'report' in cal ? /** @type {import('../index.d.ts').CalibrationResult} */ (cal).report : undefined;
  return { value: report?.outputRadius ?? NaN, basis: 'the output radius, mean over the azimuths' };
}

/**
 * The readouts (roll, radius against the expected one, heading-corrected roll, live error); returns what the dial and trace draw.
 * @param {Lookup} $ @param {Rings} rings
 * @param {{total: number, expected: Expected, card: Verification | null, heading: number | null, unit: string}} now
 */
function showValues($, rings, { total, expected, card, heading, unit: u }) {
  const roll = rings.roll.last(1)[0];
  const head = rings.head.last(1)[0];
  const radius = rings.radius.last(TRACE);
  const meanR = radius.reduce((s, v) => s + v, 0) / radius.length;
  const el = $('live-values');
  const want = expected.value;
  const ref = rings.ref.last(1)[0];
  const offset = card ? card.overall.meanDeg : 0;
  const err = Number.isFinite(ref) ? wrapDeg(roll - ref - offset) : NaN;
  Object.assign(el.dataset, { n: String(total), roll: String(roll), radius: String(meanR), expectedRadius: String(want), error: String(err) });
  $('live-roll').textContent = `${fmt(roll, 2)}°`;
  $('live-radius').textContent = `${fmt(meanR, 3)} ${u} (expected ${fmt(want, 3)} ${u}, ${expected.basis}; ${fmt((100 * (meanR - want)) / want, 2)} %)`;
  $('live-heading-roll').textContent = Number.isFinite(head) ? `${fmt(head, 2)}° at heading ${heading}°` : heading === null ? 'give the heading' : 'no azimuth offset in this calibration';
  $('live-error').textContent = Number.isFinite(err) ? `${fmt(err, 3)}° (mounting offset ${fmt(offset, 2)}° removed)` : 'no reference column';
  return { roll, ref, offset };
}

/** The deviation card's markup (degrees), or the hint to give a reference column. @param {Verification | null} card @param {boolean} noReference */
function cardHtml(card, noReference) {
  if (!card) return noReference ? '<p class="muted">Give the reference column (an encoder, degrees) to see the live error and the deviation card.</p>' : '';
  const o = card.overall, co = card.coefficients;
  return `<p>Against the reference: ${card.samples} samples, mean offset ${fmt(o.meanDeg, 3)}°, RMS ${fmt(o.rmsDeg, 3)}°, max ${fmt(o.maxDeg, 3)}° (offset removed), as <code>magcal verify</code> computes it.</p>
    <div class="table-scroll" tabindex="0" role="region" aria-label="Deviation card"><table class="azimuth-report"><caption>Deviation card: error by calibrated roll</caption>
    <thead><tr><th scope="col">Roll from (°)</th><th scope="col">to (°)</th><th scope="col">Samples</th><th scope="col">Mean (°)</th><th scope="col">RMS (°)</th><th scope="col">Max (°)</th></tr></thead>
    <tbody>${card.card.map((c) => `<tr><td>${fmt(c.fromDeg, 0)}</td><td>${fmt(c.toDeg, 0)}</td><td>${c.count}</td><td>${c.count ? fmt(c.meanDeg, 3) : '—'}</td><td>${c.count ? fmt(c.rmsDeg, 3) : '—'}</td><td>${c.count ? fmt(c.maxDeg, 3) : '—'}</td></tr>`).join('')}</tbody></table></div>
    ${co ? `<p class="muted">A + B sin r + C cos r + D sin 2r + E cos 2r: ${COEFFICIENTS.map((k) => `${k} ${fmt(co[k], 3)}°`).join(', ')}</p>` : ''}`;
}

const COEFFICIENTS = /** @type {const} */ (['A', 'B', 'C', 'D', 'E']);

/** Sizes a canvas in device pixels; returns its 2-D context in CSS pixels. @param {HTMLCanvasElement} c */
function prepare(c) {
  const dpr = Math.max(1, Math.min(4, devicePixelRatio || 1));
  const w = Math.round(c.clientWidth || 300), h = Math.round(c.clientHeight || 300);
  if (c.width !== Math.round(w * dpr) || c.height !== Math.round(h * dpr)) Object.assign(c, { width: Math.round(w * dpr), height: Math.round(h * dpr) });
  const ctx = c.getContext('2d');
  if (!ctx) throw new Error(`live check: no 2d context for #${c.id}`);
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  return { ctx, w, h };
}

/** A roll dial: 0° at the right, counter-clockwise as atan2; the reference as a dashed needle. @param {HTMLCanvasElement} c @param {number} roll @param {number} ref */
function drawDial(c, roll, ref) {
  const { ctx, w, h } = prepare(c);
  const r = Math.min(w, h) / 2 - 26, cx = w / 2, cy = h / 2;
  ctx.clearRect(0, 0, w, h);
  ctx.strokeStyle = '#7d8690';
  ctx.lineWidth = 1;
  ctx.beginPath();
  ctx.arc(cx, cy, r, 0, 2 * Math.PI);
  ctx.stroke();
  ctx.font = `11px ${FONT}`;
  ctx.fillStyle = '#555e68';
  ctx.textAlign = 'center';
  ctx.textBaseline = 'middle';
  for (let d = 0; d < 360; d += 30) {
    const a = (d * Math.PI) / 180;
    ctx.beginPath();
    ctx.moveTo(cx + (r - 6) * Math.cos(a), cy - (r - 6) * Math.sin(a));
    ctx.lineTo(cx + r * Math.cos(a), cy - r * Math.sin(a));
    ctx.stroke();
    if (d % 90 === 0) ctx.fillText(`${d}°`, cx + (r + 10) * Math.cos(a), cy - (r + 10) * Math.sin(a));
  }
  const needle = (/** @type {number} */ deg, /** @type {string} */ colour, /** @type {number[]} */ dash) => {
    const a = (deg * Math.PI) / 180;
    ctx.setLineDash(dash);
    ctx.strokeStyle = colour;
    ctx.lineWidth = 3;
    ctx.beginPath();
    ctx.moveTo(cx, cy);
    ctx.lineTo(cx + (r - 10) * Math.cos(a), cy - (r - 10) * Math.sin(a));
    ctx.stroke();
    ctx.setLineDash([]);
  };
  if (Number.isFinite(ref)) needle(ref, '#8a4f00', [6, 4]);
  if (Number.isFinite(roll)) needle(roll, '#0b5cad', []);
  ctx.fillStyle = '#1d2125';
  ctx.font = `bold 16px ${FONT}`;
  ctx.fillText(Number.isFinite(roll) ? `${roll.toFixed(1)}°` : '—', cx, cy + r / 2);
}

/** The calibrated roll (and the reference, dashed) over the last samples, -180..180. @param {HTMLCanvasElement} c @param {Float64Array} roll @param {Float64Array} ref */
function drawTrace(c, roll, ref) {
  const { ctx, w, h } = prepare(c);
  const l = 44, rgt = 8, t = 8, b = 22;
  ctx.clearRect(0, 0, w, h);
  ctx.font = `11px ${FONT}`;
  ctx.fillStyle = '#555e68';
  ctx.strokeStyle = '#d0d4da';
  ctx.textAlign = 'right';
  ctx.textBaseline = 'middle';
  const y = (/** @type {number} */ v) => t + ((180 - v) / 360) * (h - t - b);
  for (const v of [-180, -90, 0, 90, 180]) {
    ctx.beginPath();
    ctx.moveTo(l, y(v));
    ctx.lineTo(w - rgt, y(v));
    ctx.stroke();
    ctx.fillText(`${v}°`, l - 4, y(v));
  }
  ctx.textAlign = 'center';
  ctx.fillText(`last ${roll.length} samples`, (l + w - rgt) / 2, h - 8);
  const x = (/** @type {number} */ i) => l + (i / Math.max(1, TRACE - 1)) * (w - l - rgt);
  const line = (/** @type {Float64Array} */ vals, /** @type {string} */ colour, /** @type {number[]} */ dash) => {
    ctx.strokeStyle = colour;
    ctx.lineWidth = 1.5;
    ctx.setLineDash(dash);
    ctx.beginPath();
    let prev = NaN;
    vals.forEach((v0, i) => {
      const v = wrapDeg(v0);
      if (!Number.isFinite(v)) return void (prev = NaN);
      // A wrap from +180 to -180 is not drawn as a vertical line.
      if (Number.isFinite(prev) && Math.abs(v - prev) < 180) ctx.lineTo(x(i), y(v));
      else ctx.moveTo(x(i), y(v));
      prev = v;
    });
    ctx.stroke();
    ctx.setLineDash([]);
  };
  line(ref, '#8a4f00', [5, 3]);
  line(roll, '#0b5cad', []);
}
