// The document's figures 3-6 drawn live on four canvases: raw ellipses per
// azimuth, fitted centres and the optimal centre, the translated data, and
// the calibrated circles. Only what changed since the last frame is redrawn
// (one requestAnimationFrame per burst of samples).

/** Distinct colours per azimuth index (readable on white). */
export const colour = (i, n) => `hsl(${Math.round((360 * i) / Math.max(n, 1))} 75% 42%)`;

const MAX_POINTS = 1500; // per set and plot: enough to see the shape, cheap at 1 kHz

/** Bounds of several point clouds, padded, with equal x/y scale when `square`. */
function frame(canvas, boxes, square) {
  let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
  for (const b of boxes) {
    x0 = Math.min(x0, b[0]); x1 = Math.max(x1, b[1]); y0 = Math.min(y0, b[2]); y1 = Math.max(y1, b[3]);
  }
  if (!Number.isFinite(x0)) return null;
  const w = canvas.width, h = canvas.height, pad = 28;
  let sx = (w - 2 * pad) / Math.max(x1 - x0, 1e-9), sy = (h - 2 * pad) / Math.max(y1 - y0, 1e-9);
  if (square) sx = sy = Math.min(sx, sy);
  const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  return { X: (x) => w / 2 + (x - cx) * sx, Y: (y) => h / 2 - (y - cy) * sy, sx, x0, x1, y0, y1 };
}

function boxOf(x, y, dx = 0, dy = 0) {
  let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
  for (let i = 0; i < x.length; i++) {
    const a = x[i] - dx, b = y[i] - dy;
    if (a < x0) x0 = a;
    if (a > x1) x1 = a;
    if (b < y0) y0 = b;
    if (b > y1) y1 = b;
  }
  return [x0, x1, y0, y1];
}

function clear(ctx, title) {
  const { width: w, height: h } = ctx.canvas;
  ctx.fillStyle = '#ffffff';
  ctx.fillRect(0, 0, w, h);
  ctx.strokeStyle = '#d0d4da';
  ctx.strokeRect(0.5, 0.5, w - 1, h - 1);
  ctx.fillStyle = '#222';
  ctx.font = '13px system-ui, sans-serif';
  ctx.fillText(title, 8, 16);
}

function axes(ctx, f) {
  ctx.strokeStyle = '#e6e8eb';
  ctx.beginPath();
  if (f.x0 <= 0 && f.x1 >= 0) ctx.moveTo(f.X(0), 0), ctx.lineTo(f.X(0), ctx.canvas.height);
  if (f.y0 <= 0 && f.y1 >= 0) ctx.moveTo(0, f.Y(0)), ctx.lineTo(ctx.canvas.width, f.Y(0));
  ctx.stroke();
}

function dots(ctx, f, x, y, col, dx = 0, dy = 0) {
  const step = Math.max(1, Math.floor(x.length / MAX_POINTS));
  ctx.fillStyle = col;
  for (let i = 0; i < x.length; i += step) ctx.fillRect(f.X(x[i] - dx) - 1, f.Y(y[i] - dy) - 1, 2.5, 2.5);
}

function ellipse(ctx, f, e, col) {
  ctx.strokeStyle = col;
  ctx.lineWidth = 1.5;
  ctx.beginPath();
  const t = (e.angleDeg * Math.PI) / 180;
  for (let k = 0; k <= 96; k++) {
    const a = (2 * Math.PI * k) / 96;
    const u = e.semiMajor * Math.cos(a), v = e.semiMinor * Math.sin(a);
    const x = e.centre[0] + u * Math.cos(t) - v * Math.sin(t), y = e.centre[1] + u * Math.sin(t) + v * Math.cos(t);
    k ? ctx.lineTo(f.X(x), f.Y(y)) : ctx.moveTo(f.X(x), f.Y(y));
  }
  ctx.stroke();
  ctx.lineWidth = 1;
}

function cross(ctx, x, y, size, col) {
  ctx.strokeStyle = col;
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.moveTo(x - size, y), ctx.lineTo(x + size, y), ctx.moveTo(x, y - size), ctx.lineTo(x, y + size);
  ctx.stroke();
  ctx.lineWidth = 1;
}

function note(ctx, text) {
  ctx.fillStyle = '#666';
  ctx.font = '14px system-ui, sans-serif';
  ctx.textAlign = 'center';
  ctx.fillText(text, ctx.canvas.width / 2, ctx.canvas.height / 2);
  ctx.textAlign = 'left';
}

/**
 * The sets to draw: samples, colour and centre (the calibration's raw
 * centre when it is current, else the live fit's).
 */
function setsOf(session) {
  const n = session.azimuthsDeg.length;
  const rep = session.calibrationCurrent ? session.calibration.report : null;
  return session.azimuthsDeg.map((az, i) => {
    const s = session.sets.get(az);
    const r = rep?.azimuths.find((a) => a.azimuthDeg === az);
    return { az, col: colour(i, n), x: s.x.view(), y: s.y.view(), fit: s.fit, centre: r ? r.rawCentre : s.fit?.centre ?? null };
  });
}

/** Draws all four figures. */
export function drawAll(canvases, session, magcal) {
  const sets = setsOf(session).filter((s) => s.x.length > 0);
  const withCentre = sets.filter((s) => s.centre);
  const rep = session.calibrationCurrent ? session.calibration.report : null;
  const opt = rep ? rep.optimalCentre : withCentre.length
    ? [withCentre.reduce((a, s) => a + s.centre[0], 0) / withCentre.length, withCentre.reduce((a, s) => a + s.centre[1], 0) / withCentre.length]
    : null;

  // Figure 3: raw samples, one ellipse per azimuth.
  let ctx = canvases.raw.getContext('2d');
  clear(ctx, 'Raw samples per azimuth (ADC counts)');
  let f = frame(ctx.canvas, sets.map((s) => boxOf(s.x, s.y)), true);
  if (!f) note(ctx, 'Waiting for samples…');
  else {
    axes(ctx, f);
    for (const s of sets) {
      dots(ctx, f, s.x, s.y, s.col);
      if (s.fit) ellipse(ctx, f, s.fit, s.col);
    }
  }

  // Figure 4: fitted centres and the optimal centre c* (their mean).
  ctx = canvases.centres.getContext('2d');
  clear(ctx, 'Fitted centres c_i and optimal centre c*');
  f = withCentre.length ? frame(ctx.canvas, withCentre.map((s) => [s.centre[0] - 5, s.centre[0] + 5, s.centre[1] - 5, s.centre[1] + 5]), true) : null;
  if (!f) note(ctx, 'Centres appear as the fits converge');
  else {
    for (const s of withCentre) {
      // The translation d_i = c_i - c* that step 24 removes.
      ctx.strokeStyle = s.col;
      ctx.beginPath();
      ctx.moveTo(f.X(opt[0]), f.Y(opt[1]));
      ctx.lineTo(f.X(s.centre[0]), f.Y(s.centre[1]));
      ctx.stroke();
      ctx.fillStyle = s.col;
      ctx.beginPath();
      ctx.arc(f.X(s.centre[0]), f.Y(s.centre[1]), 5, 0, 2 * Math.PI);
      ctx.fill();
      ctx.fillText(`${s.az}°`, f.X(s.centre[0]) + 7, f.Y(s.centre[1]) - 6);
    }
    cross(ctx, f.X(opt[0]), f.Y(opt[1]), 9, '#111');
    ctx.fillStyle = '#111';
    ctx.fillText(`c* = (${opt[0].toFixed(1)}, ${opt[1].toFixed(1)})`, 8, ctx.canvas.height - 10);
  }

  // Figure 5: every set translated by d_i = c_i - c*.
  ctx = canvases.translated.getContext('2d');
  clear(ctx, 'Translated data (samples − d_i)');
  f = withCentre.length ? frame(ctx.canvas, withCentre.map((s) => boxOf(s.x, s.y, s.centre[0] - opt[0], s.centre[1] - opt[1])), true) : null;
  if (!f) note(ctx, 'Needs fitted centres');
  else {
    axes(ctx, f);
    for (const s of withCentre) dots(ctx, f, s.x, s.y, s.col, s.centre[0] - opt[0], s.centre[1] - opt[1]);
    cross(ctx, f.X(opt[0]), f.Y(opt[1]), 7, '#111');
  }

  // Figure 6: calibrated circles h = K (h_m - b).
  ctx = canvases.calibrated.getContext('2d');
  clear(ctx, 'Calibrated data h = K (h_m − b)');
  if (!session.calibration) {
    note(ctx, 'Calibrate to see the calibrated circles');
    return;
  }
  const out = sets.map((s) => ({ ...s, ...magcal.apply(session.calibration, s.x, s.y) }));
  const r = session.calibration.report?.outputRadius ?? 1;
  f = frame(ctx.canvas, [[-r, r, -r, r], ...out.map((s) => boxOf(s.x, s.y))], true);
  axes(ctx, f);
  ctx.strokeStyle = '#999';
  ctx.setLineDash([4, 4]);
  ctx.beginPath();
  ctx.arc(f.X(0), f.Y(0), r * f.sx, 0, 2 * Math.PI);
  ctx.stroke();
  ctx.setLineDash([]);
  for (const s of out) dots(ctx, f, s.x, s.y, s.col);
  if (!session.calibrationCurrent) {
    ctx.fillStyle = '#a15c00';
    ctx.fillText('samples changed since calibration: calibrate again', 8, ctx.canvas.height - 10);
  }
}
