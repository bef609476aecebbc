// Canvas plotting for the page's figures: a canvas sized in device pixels,
// an equal-scale frame with zoom, ticks and axes, and the marks (dots,
// ellipses, crosses, notes). plots.js draws the document's figures with
// them.
/** @typedef {{x: number, y: number, w: number, h: number, text?: string}} LabelBox a text's box, CSS px */
/** @typedef {{X: (x: number) => number, Y: (y: number) => number, s: number, x0: number, x1: number, y0: number, y1: number, pw: number, ph: number, l: number}} Frame */
/** @typedef {{ticks: {x: LabelBox[], y: LabelBox[]}, titles: {x: LabelBox, y: LabelBox}, frame: {x: number, y: number, w: number, h: number}}} Layout */
/** @typedef {HTMLCanvasElement & {__frame?: Frame | null, __layout?: Layout}} FigureCanvas */
/** @typedef {{ctx: CanvasRenderingContext2D, w: number, h: number, canvas?: FigureCanvas, left?: number}} Graphics */
/** @typedef {{k: number, cx: number, cy: number}} Zoom */
/** @typedef {{values: number[], step: number}} Ticks */
/** @typedef {{centre: number[], semiMajor: number, semiMinor: number, angleDeg: number}} Ellipse */
export const FONT = 'system-ui, -apple-system, "Segoe UI", sans-serif';
export const MARGIN = { l: 62, r: 14, t: 30, b: 44 };
/** Squares drawn per set and plot: enough to see the shape, cheap at 1 kHz. */
export const MAX_POINTS = 1500;

/**
 * Sizes the canvas backing store in device pixels; drawing is in CSS pixels.
 * @param {FigureCanvas} canvas
 * @returns {Graphics & {canvas: FigureCanvas}}
 */
export function prepare(canvas) {
  const dpr = Math.max(1, Math.min(4, globalThis.devicePixelRatio || 1));
  const cssW = Math.round(canvas.clientWidth || 460);
  const cssH = Math.round((cssW * 380) / 460);
  const W = Math.round(cssW * dpr), H = Math.round(cssH * dpr);
  if (canvas.width !== W || canvas.height !== H) Object.assign(canvas, { width: W, height: H });
  const ctx = /** @type {CanvasRenderingContext2D} */ (canvas.getContext('2d'));
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.lineWidth = 1;
  return { ctx, w: cssW, h: cssH, canvas };
}

/**
 * 1-2-5 ticks covering [lo, hi].
 * @param {number} lo @param {number} hi @returns {Ticks}
 */
export function ticks(lo, hi, target = 5) {
  const span = hi - lo;
  if (!(span > 0) || !Number.isFinite(span)) return { values: [lo], step: 1 };
  const raw = span / target;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const f = raw / mag;
  const step = (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * mag;
  const values = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) values.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return { values, step };
}

/** A tick label with as many decimals as the step needs (0.05 G is not "0.0"). */
/** @param {number} v @param {number} step */
export function fmtTick(v, step) {
  if (v !== 0 && (Math.abs(v) >= 1e6 || Math.abs(v) < 1e-4)) return v.toExponential(1);
  const d = Math.max(0, Math.min(8, -Math.floor(Math.log10(step) + 1e-9)));
  return v.toFixed(d).replace('-', '−');
}

/** Zoom per canvas id: {k: factor >= 1, cx, cy: the centre in data units}. */
/** @type {Map<string, Zoom>} */
const zooms = new Map();

/**
 * Zooms a figure by `factor` keeping the data point under (px, py) (CSS
 * pixels in the canvas; its centre when omitted) where it is. Zoom 1 is the
 * automatic frame again.
 * @param {FigureCanvas} canvas @param {number} factor @param {number} [px] @param {number} [py]
 */
export function zoomFigure(canvas, factor, px, py) {
  const f = canvas.__frame;
  if (!f) return;
  const z = zooms.get(canvas.id) ?? { k: 1, cx: (f.x0 + f.x1) / 2, cy: (f.y0 + f.y1) / 2 };
  const k = Math.min(500, Math.max(1, z.k * factor));
  if (k === 1) return zooms.delete(canvas.id);
  const x = px === undefined ? (f.x0 + f.x1) / 2 : f.x0 + (px - f.l) / f.s;
  const y = py === undefined ? (f.y0 + f.y1) / 2 : f.y0 + (MARGIN.t + f.ph - py) / f.s;
  const cx = (f.x0 + f.x1) / 2, cy = (f.y0 + f.y1) / 2;
  zooms.set(canvas.id, { k, cx: x + ((cx - x) * z.k) / k, cy: y + ((cy - y) * z.k) / k });
}
/** @param {HTMLCanvasElement} canvas */
export const resetZoom = (canvas) => zooms.delete(canvas.id);
/** @param {HTMLCanvasElement} canvas */
export const zoomOf = (canvas) => zooms.get(canvas.id)?.k ?? 1;
/** The canvas's zoom for frame(), or undefined at the automatic frame. @param {HTMLCanvasElement} canvas */
export const zoomState = (canvas) => zooms.get(canvas.id);

/**
 * Equal-scale frame around several boxes [x0, x1, y0, y1], padded 6 %; zoomed when asked; `left`: the left margin.
 * @param {number} w @param {number} h @param {number[][]} boxes @param {number} minSpan @param {Zoom | null | undefined} zoom @param {number} left
 * @returns {Frame | null}
 */
function frameWith(w, h, boxes, minSpan, zoom, left) {
  let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
  for (const b of boxes) {
    if (!b.every(Number.isFinite)) continue;
    x0 = Math.min(x0, b[0]); x1 = Math.max(x1, b[1]); y0 = Math.min(y0, b[2]); y1 = Math.max(y1, b[3]);
  }
  if (!Number.isFinite(x0)) return null;
  const span = Math.max(x1 - x0, y1 - y0, minSpan, 1e-9) * 1.12;
  const pw = w - left - MARGIN.r, ph = h - MARGIN.t - MARGIN.b;
  const s = (Math.min(pw, ph) / span) * (zoom?.k ?? 1);
  const cx = zoom ? zoom.cx : (x0 + x1) / 2, cy = zoom ? zoom.cy : (y0 + y1) / 2;
  const X0 = cx - pw / s / 2, Y0 = cy - ph / s / 2;
  return { X: (x) => left + (x - X0) * s, Y: (y) => MARGIN.t + ph - (y - Y0) * s, s, x0: X0, x1: X0 + pw / s, y0: Y0, y1: Y0 + ph / s, pw, ph, l: left };
}

const TICK_FONT = `12px ${FONT}`, TITLE_FONT = `13px ${FONT}`;
/** Gaps (CSS px): tick mark, tick label to the frame, the y title to the tick labels and to the canvas edge. */
const GAP = { tick: 6, title: 6, edge: 4 };
/** @param {Frame} f */
const tickTargets = (f) => ({ x: Math.max(3, Math.round(f.pw / 70)), y: Math.max(3, Math.round(f.ph / 55)) });

/** The widest y tick label of a frame, in CSS px. @param {CanvasRenderingContext2D} ctx @param {Frame} f */
function widestYTick(ctx, f) {
  const ty = ticks(f.y0, f.y1, tickTargets(f).y);
  ctx.font = TICK_FONT;
  return Math.max(0, ...ty.values.map((v) => ctx.measureText(fmtTick(v, ty.step)).width));
}

/**
 * The equal-scale frame with a left margin wide enough for the y tick
 * labels and the y title beside them (wide labels such as "−40000" ran
 * into the title at the fixed margin). Measured once at the default margin,
 * then framed again when the labels need more.
 * @param {Graphics} g @param {number[][]} boxes @param {Zoom | null | undefined} [zoom]
 */
export function frame(g, boxes, minSpan = 0, zoom = null) {
  const f = frameWith(g.w, g.h, boxes, minSpan, zoom, MARGIN.l);
  if (!f) return null;
  const need = Math.ceil(GAP.edge + 13 + GAP.title + widestYTick(g.ctx, f) + GAP.tick);
  return need <= MARGIN.l ? f : frameWith(g.w, g.h, boxes, minSpan, zoom, need);
}

/** @param {Graphics} g @param {string} title */
export function clear(g, title, zoom = 1) {
  const { ctx, w, h } = g;
  ctx.fillStyle = '#ffffff';
  ctx.fillRect(0, 0, w, h);
  ctx.strokeStyle = '#d0d4da';
  ctx.strokeRect(0.5, 0.5, w - 1, h - 1);
  ctx.fillStyle = '#1d2125';
  ctx.font = `600 14px ${FONT}`;
  ctx.textBaseline = 'alphabetic';
  ctx.fillText(title, 8, 19);
  if (zoom > 1) {
    ctx.save();
    ctx.font = `12px ${FONT}`;
    ctx.textAlign = 'right';
    ctx.fillStyle = '#555e68';
    ctx.fillText(`zoom ×${zoom < 10 ? zoom.toFixed(1) : zoom.toFixed(0)}`, w - 8, h - 6);
    ctx.restore();
  }
}

/** The grid lines at the ticks and the zero lines, inside the frame. @param {CanvasRenderingContext2D} ctx @param {Frame} f @param {Ticks} tx @param {Ticks} ty */
function grid(ctx, f, tx, ty) {
  const { l } = f, t = MARGIN.t;
  ctx.save();
  ctx.beginPath();
  ctx.rect(l, t, f.pw, f.ph);
  ctx.clip();
  ctx.strokeStyle = '#eceef1';
  ctx.beginPath();
  for (const v of tx.values) ctx.moveTo(Math.round(f.X(v)) + 0.5, t), ctx.lineTo(Math.round(f.X(v)) + 0.5, t + f.ph);
  for (const v of ty.values) ctx.moveTo(l, Math.round(f.Y(v)) + 0.5), ctx.lineTo(l + f.pw, Math.round(f.Y(v)) + 0.5);
  ctx.stroke();
  ctx.strokeStyle = '#b9bfc6';
  ctx.beginPath();
  if (f.x0 <= 0 && f.x1 >= 0) ctx.moveTo(Math.round(f.X(0)) + 0.5, t), ctx.lineTo(Math.round(f.X(0)) + 0.5, t + f.ph);
  if (f.y0 <= 0 && f.y1 >= 0) ctx.moveTo(l, Math.round(f.Y(0)) + 0.5), ctx.lineTo(l + f.pw, Math.round(f.Y(0)) + 0.5);
  ctx.stroke();
  ctx.restore();
}

/**
 * A text's box {x, y, w, h} (CSS px) drawn at (x, y) with the context's alignment and baseline.
 * @param {CanvasRenderingContext2D} ctx @param {string} text @param {number} x @param {number} y @returns {LabelBox}
 */
function textBox(ctx, text, x, y) {
  const m = ctx.measureText(text);
  return { x: x - m.actualBoundingBoxLeft, y: y - m.actualBoundingBoxAscent, w: m.actualBoundingBoxLeft + m.actualBoundingBoxRight, h: m.actualBoundingBoxAscent + m.actualBoundingBoxDescent };
}

/** Tick marks and labels on both axes; returns the labels' boxes. @param {CanvasRenderingContext2D} ctx @param {Frame} f @param {Ticks} tx @param {Ticks} ty */
function tickLabels(ctx, f, tx, ty) {
  const bottom = MARGIN.t + f.ph;
  /** @type {{x: LabelBox[], y: LabelBox[]}} */
  const boxes = { x: [], y: [] };
  ctx.fillStyle = '#3c434a';
  ctx.font = TICK_FONT;
  ctx.textAlign = 'center';
  ctx.textBaseline = 'top';
  ctx.beginPath();
  for (const v of tx.values) {
    const x = f.X(v), label = fmtTick(v, tx.step);
    ctx.moveTo(x, bottom), ctx.lineTo(x, bottom + 4);
    ctx.fillText(label, x, bottom + GAP.tick);
    boxes.x.push({ text: label, ...textBox(ctx, label, x, bottom + GAP.tick) });
  }
  ctx.textAlign = 'right';
  ctx.textBaseline = 'middle';
  for (const v of ty.values) {
    const y = f.Y(v), label = fmtTick(v, ty.step);
    ctx.moveTo(f.l - 4, y), ctx.lineTo(f.l, y);
    ctx.fillText(label, f.l - GAP.tick, y);
    boxes.y.push({ text: label, ...textBox(ctx, label, f.l - GAP.tick, y) });
  }
  ctx.stroke();
  return boxes;
}

/**
 * The axis titles: x centred under the tick labels, y turned a quarter left of the widest y tick label; returns their boxes.
 * @param {CanvasRenderingContext2D} ctx @param {Frame} f @param {number} h @param {string} xl @param {string} yl @param {LabelBox[]} yTicks
 */
function titles(ctx, f, h, xl, yl, yTicks) {
  ctx.font = TITLE_FONT;
  ctx.textAlign = 'center';
  ctx.textBaseline = 'bottom';
  const xc = f.l + f.pw / 2;
  ctx.fillText(xl, xc, h - 4);
  const x = textBox(ctx, xl, xc, h - 4);
  const left = Math.min(f.l - GAP.tick, ...yTicks.map((b) => b.x));
  ctx.textBaseline = 'middle';
  const m = ctx.measureText(yl);
  const thick = m.actualBoundingBoxAscent + m.actualBoundingBoxDescent;
  const cx = Math.max(GAP.edge + thick / 2, left - GAP.title - thick / 2), cy = MARGIN.t + f.ph / 2;
  ctx.save();
  ctx.translate(cx, cy);
  ctx.rotate(-Math.PI / 2);
  ctx.fillText(yl, 0, 0);
  ctx.restore();
  // Turned a quarter left: the text's width runs up the page, its ascent to the left.
  const y = { x: cx - m.actualBoundingBoxAscent, y: cy - m.actualBoundingBoxRight, w: thick, h: m.actualBoundingBoxLeft + m.actualBoundingBoxRight };
  return { x: { text: xl, ...x }, y: { text: yl, ...y } };
}

/**
 * Grid, ticks with labels and the axis titles (with the unit). The boxes of
 * every label are kept as the canvas's `__layout` ({ticks: {x, y}, titles:
 * {x, y}}, CSS px), which the browser tests compare for overlaps.
 * @param {Graphics} g @param {Frame} f @param {string} xl @param {string} yl
 */
export function axes(g, f, xl, yl) {
  const { ctx, h } = g;
  const n = tickTargets(f);
  const tx = ticks(f.x0, f.x1, n.x), ty = ticks(f.y0, f.y1, n.y);
  grid(ctx, f, tx, ty);
  ctx.strokeStyle = '#8d959e';
  ctx.strokeRect(f.l + 0.5, MARGIN.t + 0.5, f.pw, f.ph);
  const tickBoxes = tickLabels(ctx, f, tx, ty);
  const titleBoxes = titles(ctx, f, h, xl, yl, tickBoxes.y);
  ctx.textAlign = 'left';
  ctx.textBaseline = 'alphabetic';
  g.left = f.l;
  if (g.canvas) g.canvas.__layout = { ticks: tickBoxes, titles: titleBoxes, frame: { x: f.l, y: MARGIN.t, w: f.pw, h: f.ph } };
}

/**
 * The figure's text alternative: what it shows and its axis ranges, with the unit.
 * @param {HTMLCanvasElement} canvas @param {string} text @param {Frame | null} [f] @param {string} [unit]
 */
export function describe(canvas, text, f, unit) {
  const t = f ? ticks(f.x0, f.x1) : null;
  const range = f && t ? `; x from ${fmtTick(f.x0, t.step / 10)} to ${fmtTick(f.x1, t.step / 10)} ${unit}, y from ${fmtTick(f.y0, t.step / 10)} to ${fmtTick(f.y1, t.step / 10)} ${unit}` : '';
  const label = `${text}${range}`;
  if (canvas.getAttribute('aria-label') !== label) canvas.setAttribute('aria-label', label);
}

/** @param {Graphics} g @param {Frame} f */
export function clipPlot(g, f) {
  g.ctx.save();
  g.ctx.beginPath();
  g.ctx.rect(f.l, MARGIN.t, f.pw, f.ph);
  g.ctx.clip();
}

/**
 * At most MAX_POINTS squares of a set, as one path filled once: a fill per
 * square cost 20-60 ms a frame for 8 azimuths in three figures.
 * @param {CanvasRenderingContext2D} ctx @param {Frame} f @param {ArrayLike<number>} x @param {ArrayLike<number>} y @param {string} col
 */
export function dots(ctx, f, x, y, col, dx = 0, dy = 0, size = 2.2) {
  const step = Math.max(1, Math.floor(x.length / MAX_POINTS));
  ctx.fillStyle = col;
  const h = size / 2;
  ctx.beginPath();
  for (let i = 0; i < x.length; i += step) ctx.rect(f.X(x[i] - dx) - h, f.Y(y[i] - dy) - h, size, size);
  ctx.fill();
}

/** @param {CanvasRenderingContext2D} ctx @param {Frame} f @param {Ellipse} e @param {string} col */
export function ellipse(ctx, f, e, col, width = 1.6, dx = 0, dy = 0) {
  ctx.strokeStyle = col;
  ctx.lineWidth = width;
  ctx.beginPath();
  const t = (e.angleDeg * Math.PI) / 180;
  for (let k = 0; k <= 120; k++) {
    const a = (2 * Math.PI * k) / 120;
    const u = e.semiMajor * Math.cos(a), v = e.semiMinor * Math.sin(a);
    const x = e.centre[0] - dx + u * Math.cos(t) - v * Math.sin(t), y = e.centre[1] - dy + u * Math.sin(t) + v * Math.cos(t);
    k ? ctx.lineTo(f.X(x), f.Y(y)) : ctx.moveTo(f.X(x), f.Y(y));
  }
  ctx.stroke();
  ctx.lineWidth = 1;
}

/** @param {CanvasRenderingContext2D} ctx @param {number} x @param {number} y @param {number} size @param {string} col */
export function cross(ctx, x, y, size, col) {
  ctx.strokeStyle = col;
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.moveTo(x - size, y), ctx.lineTo(x + size, y), ctx.moveTo(x, y - size), ctx.lineTo(x, y + size);
  ctx.stroke();
  ctx.lineWidth = 1;
}

/** @param {Graphics} g @param {string} text */
export function note(g, text) {
  const { ctx, w, h } = g;
  ctx.fillStyle = '#555e68';
  ctx.font = `14px ${FONT}`;
  ctx.textAlign = 'center';
  ctx.fillText(text, w / 2, h / 2);
  ctx.textAlign = 'left';
}

/** @param {Graphics} g @param {string} text */
export function corner(g, text, col = '#1d2125', line = 0) {
  const { ctx } = g;
  const left = g.left ?? MARGIN.l;
  ctx.font = `12px ${FONT}`;
  const wd = ctx.measureText(text).width;
  const y = MARGIN.t + 6 + 16 * line;
  ctx.fillStyle = 'rgb(255 255 255 / 85%)';
  ctx.fillRect(left + 4, y - 1, wd + 8, 16);
  ctx.fillStyle = col;
  ctx.textBaseline = 'top';
  ctx.fillText(text, left + 8, y + 1);
  ctx.textBaseline = 'alphabetic';
}
