// The figures' controls: PNG export, zoom by the buttons under each figure,
// Ctrl + wheel (or a trackpad pinch) around the pointer, a double click
// back to the whole figure, and a redraw when a canvas changes size.
import { figurePng } from './plots.js';
import { zoomFigure, resetZoom } from './canvas-plot.js';
import { $as, state } from './page.js';
import { canvases, schedule } from './render.js';

export function wireFigures() {
  for (const b of document.querySelectorAll('button.png')) {
    if (!(b instanceof HTMLButtonElement)) continue;
    b.addEventListener('click', async () => {
      const blob = await figurePng($as(String(b.dataset.canvas), HTMLCanvasElement), state.session);
      const url = URL.createObjectURL(blob);
      const a = Object.assign(document.createElement('a'), { href: url, download: `magcal-${b.dataset.canvas}.png` });
      document.body.append(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(url), 1000);
    });
  }
  for (const b of document.querySelectorAll('button.zoom')) {
    if (!(b instanceof HTMLButtonElement)) continue;
    b.addEventListener('click', () => {
      zoomFigure($as(String(b.dataset.canvas), HTMLCanvasElement), Number(b.dataset.factor));
      schedule();
    });
  }
  for (const c of Object.values(canvases)) {
    c.addEventListener('wheel', (e) => {
      if (!e.ctrlKey) return;
      e.preventDefault();
      const r = c.getBoundingClientRect();
      zoomFigure(c, e.deltaY < 0 ? 1.25 : 0.8, e.clientX - r.left, e.clientY - r.top);
      schedule();
    }, { passive: false });
    c.addEventListener('dblclick', () => {
      resetZoom(c);
      schedule();
    });
  }
  // Canvases follow their CSS size (and the device pixel ratio).
  new ResizeObserver(() => schedule()).observe($as('plot-raw', HTMLCanvasElement));
}
