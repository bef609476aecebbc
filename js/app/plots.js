// The document's figures 3-6 drawn live on four canvases: raw ellipses per
// azimuth, fitted centres and the optimal centre, the translated data, and
// the calibrated circle. Hand-drawn canvas rather than a plotting library:
// at most 1,500 points per azimuth and figure are drawn (sub-sampled), so a
// frame costs a few ms at any sample rate, the page stays dependency-free
// (no bundler, works offline from a static folder), and the figures need
// only equal-scale axes, ticks, ellipses and circles (canvas-plot.js).
import { labelOf } from './set-labels.js';
import { axes, clear, clipPlot, corner, cross, describe, dots, ellipse, fmtTick, frame, note, prepare, ticks, zoomOf, zoomState, FONT, MARGIN, MAX_POINTS } from './canvas-plot.js';

/** @typedef {import('./session-internals').AppSession} AppSession */
/** @typedef {import('./session-internals').SessionSet} SessionSet */
/** @typedef {import('../index.d.ts').Magcal} Magcal */
/** @typedef {import('../index.d.ts').CalibrationReport} CalibrationReport */
/** @typedef {import('./canvas-plot.js').LabelBox} LabelBox */
/** @typedef {import('./canvas-plot.js').Frame} Frame */
/** A figure's canvas, with the centre labels of Fig. 4 (for the tests). @typedef {import('./canvas-plot.js').FigureCanvas & {__labels?: LabelBox[]}} PlotCanvas */
/** [x0, x1, y0, y1] @typedef {number[]} Box */
/**
 * A set as the figures draw it: its samples, colour, bounding box, live fit and centre.
 * @typedef {{az: number, col: string, x: Float64Array, y: Float64Array, box: Box, fit: import('../index.d.ts').EllipseFit | null, centre: number[] | null}} DrawnSet
 */
/** @typedef {DrawnSet & {centre: number[]}} CentredSet */
/** What the four figures share (figureView). @typedef {{unit: string, focus: number | null, sets: DrawnSet[], withCentre: CentredSet[], opt: number[] | null}} View */

/**
 * A palette that separates 12 azimuths (Tableau 10 plus two; every colour
 * darker than the page's light grid), then distinct hues with alternating
 * lightness beyond that.
 */
const PALETTE = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2', '#a6a614', '#17becf', '#7f7f7f', '#393b79', '#ad494a'];
/** @param {number} i @param {number} n */
export const colour = (i, n) => (n <= PALETTE.length ? PALETTE[i % PALETTE.length] : `hsl(${Math.round((360 * i) / n)} 80% ${i % 2 ? 32 : 45}%)`);

const plural = (/** @type {number} */ n, /** @type {string} */ w) => `${n} ${w}${n === 1 ? '' : 's'}`;
/** Radial errors in Fig. 6 are drawn this many times larger. */
export const RADIAL_GAIN = 10;
/** Fig. 6's band: a calibration within ±1 % of the radius looks like one ring. */
const BAND = 0.01;
/**
 * Fig. 6's radial scale: radius 1 + RADIAL_GAIN * e for small errors e,
 * compressed smoothly (tanh) beyond that, so a bad calibration shows as a
 * clearly non-circular ring instead of folding through the centre.
 */
const SPREAD = 0.45;
const radial = (/** @type {number} */ e) => 1 + SPREAD * Math.tanh((RADIAL_GAIN * e) / SPREAD);

/** @param {Float64Array} x @param {Float64Array} y @param {number} [from] @param {Box} [box] @returns {Box} */
function boxOf(x, y, from = 0, box = [Infinity, -Infinity, Infinity, -Infinity]) {
  let [x0, x1, y0, y1] = box;
  for (let i = from; i < x.length; i++) {
    const a = x[i], b = y[i];
    if (a < x0) x0 = a;
    if (a > x1) x1 = a;
    if (b < y0) y0 = b;
    if (b > y1) y1 = b;
  }
  return [x0, x1, y0, y1];
}

/**
 * Each azimuth's bounding box, extended by the samples added since the last
 * frame instead of scanning all of them every frame (800,000 samples took
 * 10-20 ms a frame). Samples are only appended, or cleared (Redo): a count
 * that went down or a different first sample starts the box again.
 */
/** @type {WeakMap<SessionSet, {n: number, x0: number, y0: number, box: Box}>} */
let bounds = new WeakMap();
/** @param {SessionSet} set @param {Float64Array} x @param {Float64Array} y */
function boundsOf(set, x, y) {
  const c = bounds.get(set);
  if (c && x.length >= c.n && (c.n === 0 || (x[0] === c.x0 && y[0] === c.y0))) {
    if (x.length > c.n) Object.assign(c, { box: boxOf(x, y, c.n, c.box), n: x.length, x0: x[0], y0: y[0] });
    return c.box;
  }
  const box = boxOf(x, y);
  bounds.set(set, { n: x.length, x0: x[0], y0: y[0], box });
  return box;
}
/** Brings an azimuth's box up to date now (an import does it one azimuth per task, not all in its first frame). */
export const updateBounds = (/** @type {SessionSet} */ set) => void boundsOf(set, set.x.view(), set.y.view());
/** Forgets every cached box (an azimuth's samples were discarded). */
export const forgetBounds = () => (bounds = new WeakMap());
const shifted = (/** @type {Box} */ b, /** @type {number} */ dx, /** @type {number} */ dy) => [b[0] - dx, b[1] - dx, b[2] - dy, b[3] - dy];


/** A set's colour, faded when another azimuth has the focus. @param {DrawnSet} s @param {number | null | undefined} focus */
const tint = (s, focus) => (focus === null || focus === undefined || focus === s.az ? s.col : 'rgb(170 176 184 / 35%)');
/**
 * Focused set drawn last (on top).
 * @template {{az: number}} S
 * @param {S[]} sets @param {number | null | undefined} focus
 * @returns {S[]}
 */
const ordered = (sets, focus) => (focus === null || focus === undefined ? sets : [...sets.filter((s) => s.az !== focus), ...sets.filter((s) => s.az === focus)]);

/** The calibration's report, or null (none, or a calibration without one). @param {AppSession['calibration']} cal */
const reportOf = (cal) => (cal && 'report' in cal ? cal.report : null);

/**
 * The report's entry of the set at azimuth slot `az`: by its azimuth, or by its name for a set of unknown heading.
 * @param {CalibrationReport | null | undefined} rep @param {AppSession} session @param {number} az
 */
function entryOf(rep, session, az) {
  const label = labelOf(session, az);
  return rep?.azimuths.find((a) => (label === null ? a.azimuthDeg === az : a.label === label));
}

/**
 * The sets to draw: samples, colour and centre (the calibration's raw
 * centre when it is current, else the live fit's).
 * @param {AppSession} session
 * @returns {DrawnSet[]}
 */
function setsOf(session) {
  const n = session.azimuthsDeg.length;
  const rep = session.calibrationCurrent ? reportOf(session.calibration) : null;
  return session.azimuthsDeg.map((az, i) => {
    const s = session.set(az);
    const r = entryOf(rep, session, az);
    const x = s.x.view(), y = s.y.view();
    return { az, col: colour(i, n), x, y, box: boundsOf(s, x, y), fit: s.fit, centre: r ? r.rawCentre : s.fit?.centre ?? null };
  });
}

/** Sub-sampled calibrated points, recomputed only when the samples or the calibration change. */
/** @type {WeakMap<import('../index.d.ts').Calibration, {key: string, out: DrawnSet[]}>} */
const appliedCache = new WeakMap();
/**
 * @param {AppSession} session @param {Magcal} magcal @param {DrawnSet[]} sets
 * @param {import('../index.d.ts').Calibration} cal the session's calibration
 */
function calibratedPoints(session, magcal, sets, cal) {
  const key = `${session.revision}`;
  const rep = reportOf(cal);
  const hit = appliedCache.get(cal);
  if (hit && hit.key === key) return hit.out;
  const out = sets.map((s) => {
    const step = Math.max(1, Math.floor(s.x.length / MAX_POINTS));
    const n = Math.ceil(s.x.length / step);
    const x = new Float64Array(n), y = new Float64Array(n);
    // Each azimuth's own centre shift d_i removed first (the document's
    // step 24), so every azimuth lands on the same circle when K and b hold.
    const d = entryOf(rep, session, s.az)?.translation ?? [0, 0];
    for (let i = 0, k = 0; i < s.x.length; i += step, k++) x[k] = s.x[i] - d[0], y[k] = s.y[i] - d[1];
    return { ...s, ...magcal.apply(cal, x, y) };
  });
  appliedCache.set(cal, { key, out });
  return out;
}

/**
 * What the four figures share: the unit, the highlighted azimuth, the sets
 * with samples, those with a centre, and the optimal centre (the
 * calibration's when current, else the mean of the live centres).
 * @param {AppSession} session @param {{unit?: string, focus?: number | null}} view
 * @returns {View}
 */
function figureView(session, view) {
  const sets = setsOf(session).filter((s) => s.x.length > 0);
  const withCentre = sets.filter(hasCentre);
  const rep = session.calibrationCurrent ? reportOf(session.calibration) : null;
  const opt = rep ? rep.optimalCentre : withCentre.length
    ? [withCentre.reduce((a, s) => a + s.centre[0], 0) / withCentre.length, withCentre.reduce((a, s) => a + s.centre[1], 0) / withCentre.length]
    : null;
  return { unit: view.unit || 'counts', focus: view.focus ?? null, sets, withCentre, opt };
}

/** @param {DrawnSet} s @returns {s is CentredSet} */
function hasCentre(s) {
  return !!s.centre;
}

/** Figure 3: raw samples, one ellipse per azimuth. @param {PlotCanvas} canvas @param {AppSession} session @param {Magcal} magcal @param {View} v */
function drawRaw(canvas, session, magcal, v) {
  const { unit, focus, sets } = v;
  const g = prepare(canvas);
  clear(g, 'Raw samples and fitted ellipses', zoomOf(canvas));
  const f = frame(g, sets.map((s) => s.box), 0, zoomState(canvas));
  canvas.__frame = f;
  describe(canvas, `Fig. 3: raw samples of ${plural(sets.length, 'azimuth')} with their fitted ellipses`, f, unit);
  if (!f) note(g, 'Waiting for samples…');
  else {
    axes(g, f, `x (${unit})`, `y (${unit})`);
    clipPlot(g, f);
    for (const s of ordered(sets, focus)) dots(g.ctx, f, s.x, s.y, tint(s, focus), 0, 0, 3);
    for (const s of ordered(sets, focus)) if (s.fit) ellipse(g.ctx, f, s.fit, '#ffffff', 2.2), ellipse(g.ctx, f, s.fit, focus === null || focus === s.az ? '#1d2125' : 'rgb(120 126 134 / 40%)', 0.8);
    g.ctx.restore();
    corner(g, `${sets.length} of ${plural(session.azimuthsDeg.length, 'azimuth')}`);
  }
}

/** Figure 4: fitted centres and the optimal centre c* (their mean). @param {PlotCanvas} canvas @param {AppSession} session @param {Magcal} magcal @param {View} v */
function drawCentres(canvas, session, magcal, v) {
  const { unit, focus, withCentre, opt } = v;
  const g = prepare(canvas);
  clear(g, 'Fitted centres cᵢ and optimal centre c*', zoomOf(canvas));
  const radius = withCentre.length ? withCentre.reduce((a, s) => a + (s.fit ? (s.fit.semiMajor + s.fit.semiMinor) / 2 : 0), 0) / withCentre.length : 0;
  // opt is there whenever a set has a centre (figureView).
  const f = withCentre.length && opt ? frame(g, withCentre.map((s) => [s.centre[0], s.centre[0], s.centre[1], s.centre[1]]).concat([[opt[0], opt[0], opt[1], opt[1]]]), Math.max(radius * 0.02, 1e-6), zoomState(canvas)) : null;
  canvas.__frame = f;
  describe(canvas, `Fig. 4: ${plural(withCentre.length, 'fitted centre')} and the optimal centre c*${opt ? ` at (${opt[0].toPrecision(6)}, ${opt[1].toPrecision(6)}) ${unit}` : ''}`, f, unit);
  if (!f || !opt) note(g, 'Centres appear as the fits converge');
  else {
    axes(g, f, `x (${unit})`, `y (${unit})`);
    const ctx = g.ctx;
    clipPlot(g, f);
    const ox = f.X(opt[0]), oy = f.Y(opt[1]);
    for (const s of ordered(withCentre, focus)) {
      // The translation d_i = c_i - c* that step 24 removes.
      const col = tint(s, focus);
      const px = f.X(s.centre[0]), py = f.Y(s.centre[1]);
      ctx.strokeStyle = col;
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      ctx.moveTo(ox, oy);
      ctx.lineTo(px, py);
      ctx.stroke();
      ctx.fillStyle = col;
      ctx.beginPath();
      ctx.arc(px, py, 5, 0, 2 * Math.PI);
      ctx.fill();
    }
    canvas.__labels = labelCentres(ctx, f, withCentre, ox, oy, focus);
    cross(ctx, ox, oy, 9, '#111');
    ctx.restore();
    corner(g, `c* = (${fmtTick(opt[0], 10 / f.s)}, ${fmtTick(opt[1], 10 / f.s)}) ${unit}`);
  }
}

/**
 * Each centre's azimuth label at the first of 24 spots around it, starting
 * outwards from c*, that lies inside the frame (the plot is clipped to it)
 * and overlaps no other label, centre or c* itself; returns the label boxes.
 * @param {CanvasRenderingContext2D} ctx @param {Frame} f @param {CentredSet[]} withCentre @param {number} ox @param {number} oy
 * @param {number | null} focus
 * @returns {LabelBox[]}
 */
function labelCentres(ctx, f, withCentre, ox, oy, focus) {
  ctx.font = `12px ${FONT}`;
  const boxes = withCentre.map((s) => ({ x: f.X(s.centre[0]) - 6, y: f.Y(s.centre[1]) - 6, w: 12, h: 12 })).concat([{ x: ox - 10, y: oy - 10, w: 20, h: 20 }]);
  const hits = (/** @type {LabelBox} */ b) => boxes.some((o) => b.x < o.x + o.w && o.x < b.x + b.w && b.y < o.y + o.h && o.y < b.y + b.h);
  const top = MARGIN.t, left = f.l, right = f.l + f.pw, bottom = MARGIN.t + f.ph;
  const inside = (/** @type {LabelBox} */ b) => b.x >= left && b.x + b.w <= right && b.y >= top && b.y + b.h <= bottom;
  /** @type {LabelBox[]} */
  const labels = [];
  for (const s of withCentre) {
    const px = f.X(s.centre[0]), py = f.Y(s.centre[1]);
    let a0 = Math.atan2(py - oy, px - ox);
    if (!Number.isFinite(a0) || (px === ox && py === oy)) a0 = -Math.PI / 4;
    const label = `${s.az}°`;
    const wd = ctx.measureText(label).width;
    /** @type {LabelBox | null} */
    let best = null;
    for (let k = 0; k < 24 && !best; k++) {
      const a = a0 + (k % 2 ? 1 : -1) * Math.ceil(k / 2) * (Math.PI / 6);
      const r = k < 12 ? 10 : 22;
      const cx = px + (r + wd / 2) * Math.cos(a), cy = py + (r + 6) * Math.sin(a);
      const b = { x: cx - wd / 2, y: cy - 7, w: wd, h: 14 };
      if (inside(b) && !hits(b)) best = b;
    }
    // No free spot: beside the centre, moved inside the frame.
    best ??= { x: Math.min(Math.max(px + 8, left), right - wd), y: Math.min(Math.max(py - 18, top), bottom - 14), w: wd, h: 14 };
    boxes.push(best);
    labels.push({ text: label, ...best });
    ctx.fillStyle = focus === null || focus === s.az ? '#1d2125' : '#8d959e';
    ctx.textBaseline = 'middle';
    ctx.fillText(label, best.x, best.y + 7);
    ctx.textBaseline = 'alphabetic';
  }
  return labels;
}

/** Figure 5: every set translated by d_i = c_i - c*. @param {PlotCanvas} canvas @param {AppSession} session @param {Magcal} magcal @param {View} v */
function drawTranslated(canvas, session, magcal, v) {
  const { unit, focus, withCentre, opt } = v;
  const g = prepare(canvas);
  clear(g, 'Translated data (samples − dᵢ)', zoomOf(canvas));
  const f = withCentre.length && opt ? frame(g, withCentre.map((s) => shifted(s.box, s.centre[0] - opt[0], s.centre[1] - opt[1])), 0, zoomState(canvas)) : null;
  canvas.__frame = f;
  describe(canvas, `Fig. 5: the samples of ${plural(withCentre.length, 'azimuth')} moved by minus their translation d_i`, f, unit);
  if (!f || !opt) note(g, 'Needs fitted centres');
  else {
    axes(g, f, `x (${unit})`, `y (${unit})`);
    clipPlot(g, f);
    for (const s of ordered(withCentre, focus)) dots(g.ctx, f, s.x, s.y, tint(s, focus), s.centre[0] - opt[0], s.centre[1] - opt[1]);
    cross(g.ctx, f.X(opt[0]), f.Y(opt[1]), 7, '#111');
    g.ctx.restore();
    corner(g, 'each azimuth moved by −dᵢ');
  }
}

/**
 * Figure 6: calibrated samples h = K (h_m - d_i - b), each azimuth scaled
 * by its own mean radius (the field's horizontal part differs with the
 * azimuth; the roll only needs circles). Radial errors are magnified, so a
 * good calibration is visibly one thin ring inside the ±1 % band and a bad
 * one (ellipses, wrong centre) visibly is not.
 * @param {PlotCanvas} canvas @param {AppSession} session @param {Magcal} magcal @param {View} v
 */
function drawCalibrated(canvas, session, magcal, v) {
  const { focus, sets } = v;
  const g = prepare(canvas);
  clear(g, 'Calibrated h = K (h_m − dᵢ − b) / rᵢ', zoomOf(canvas));
  if (!session.calibration) {
    note(g, 'Calibrate to see the calibrated circle');
    describe(canvas, 'Fig. 6: no calibration yet');
    return;
  }
  const out = calibratedPoints(session, magcal, sets, session.calibration);
  const lim = 1 + SPREAD * 1.05;
  const f = frame(g, [[-lim, lim, -lim, lim]], 0, zoomState(canvas));
  canvas.__frame = f;
  if (!f) return; // (a fixed box always has a frame)
  axes(g, f, 'hₓ / rᵢ', 'hᵧ / rᵢ');
  const ctx = g.ctx;
  clipPlot(g, f);
  const rIn = radial(-BAND), rOut = radial(BAND);
  ctx.fillStyle = 'rgb(31 122 58 / 14%)';
  ctx.beginPath();
  ctx.arc(f.X(0), f.Y(0), rOut * f.s, 0, 2 * Math.PI);
  ctx.arc(f.X(0), f.Y(0), rIn * f.s, 0, 2 * Math.PI, true);
  ctx.fill();
  ctx.strokeStyle = '#5b636b';
  ctx.setLineDash([5, 4]);
  ctx.beginPath();
  ctx.arc(f.X(0), f.Y(0), f.s, 0, 2 * Math.PI);
  ctx.stroke();
  ctx.setLineDash([]);
  let sum2 = 0, n = 0, worst = 0;
  for (const s of ordered(out, focus)) {
    let rsum = 0;
    for (let i = 0; i < s.x.length; i++) rsum += Math.hypot(s.x[i], s.y[i]);
    const ri = rsum / Math.max(1, s.x.length);
    if (!(ri > 0)) continue;
    ctx.fillStyle = tint(s, focus);
    ctx.beginPath();
    for (let i = 0; i < s.x.length; i++) {
      const rho = Math.hypot(s.x[i], s.y[i]) / ri;
      if (!(rho > 0)) continue;
      const e = rho - 1;
      sum2 += e * e, n++, (worst = Math.max(worst, Math.abs(e)));
      const k = radial(e) / rho / ri;
      ctx.rect(f.X(s.x[i] * k) - 1.2, f.Y(s.y[i] * k) - 1.2, 2.4, 2.4);
    }
    ctx.fill();
  }
  ctx.restore();
  const rms = n ? Math.sqrt(sum2 / n) : 0;
  corner(g, `radial error ×${RADIAL_GAIN} · band ±${BAND * 100}%`);
  corner(g, `RMS ${(100 * rms).toFixed(2)}% · max ${(100 * worst).toFixed(2)}%`, worst <= BAND ? '#1a6b32' : '#b3261e', 1);
  if (!session.calibrationCurrent) corner(g, 'samples changed: calibrate again', '#8a4f00', 2);
  describe(canvas, `Fig. 6: calibrated samples, each azimuth scaled to its mean radius, radial error magnified ${RADIAL_GAIN} times; ` +
    `radius error RMS ${(100 * rms).toFixed(2)}%, largest ${(100 * worst).toFixed(2)}%, ${worst <= BAND ? 'inside' : 'outside'} the ±${BAND * 100}% band`);
  canvas.dataset.radiusRms = String(rms);
  canvas.dataset.radiusMax = String(worst);
}

/**
 * Draws the four figures, or those named in `view.figures` ('raw',
 * 'centres', 'translated', 'calibrated').
 * @param {{raw: PlotCanvas, centres: PlotCanvas, translated: PlotCanvas, calibrated: PlotCanvas}} canvases
 * @param {AppSession} session @param {Magcal} magcal
 * @param {{unit?: string, focus?: number | null, figures?: string[]}} [view]
 */
export function drawAll(canvases, session, magcal, view = {}) {
  const v = figureView(session, view);
  const want = (/** @type {string} */ k) => !view.figures || view.figures.includes(k);
  if (want('raw')) drawRaw(canvases.raw, session, magcal, v);
  if (want('centres')) drawCentres(canvases.centres, session, magcal, v);
  if (want('translated')) drawTranslated(canvases.translated, session, magcal, v);
  if (want('calibrated')) drawCalibrated(canvases.calibrated, session, magcal, v);
}
/**
 * A PNG of a figure with the azimuth legend under it (the canvas at its
 * device resolution plus a legend strip).
 * @param {HTMLCanvasElement} canvas @param {AppSession} session
 * @returns {Promise<Blob>}
 */
export function figurePng(canvas, session) {
  const dpr = canvas.width / (canvas.clientWidth || canvas.width);
  const items = session.azimuthsDeg.map((az, i) => ({ label: `${az}°`, col: colour(i, session.azimuthsDeg.length) }));
  const perRow = Math.max(1, Math.floor(canvas.width / (64 * dpr)));
  const rows = Math.ceil(items.length / perRow);
  const out = document.createElement('canvas');
  out.width = canvas.width;
  out.height = canvas.height + Math.round((rows * 20 + 8) * dpr);
  const ctx = out.getContext('2d');
  if (!ctx) return Promise.reject(new Error('figurePng: no 2d context for the PNG'));
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, out.width, out.height);
  ctx.drawImage(canvas, 0, 0);
  ctx.scale(dpr, dpr);
  ctx.font = `12px ${FONT}`;
  items.forEach((it, k) => {
    const x = 8 + (k % perRow) * 64, y = canvas.height / dpr + 6 + Math.floor(k / perRow) * 20;
    ctx.fillStyle = it.col;
    ctx.beginPath();
    ctx.arc(x + 6, y + 7, 5, 0, 2 * Math.PI);
    ctx.fill();
    ctx.fillStyle = '#1d2125';
    ctx.fillText(it.label, x + 15, y + 11);
  });
  return new Promise((resolve, reject) => out.toBlob((b) => (b ? resolve(b) : reject(new Error('figurePng: the canvas gave no PNG'))), 'image/png'));
}
