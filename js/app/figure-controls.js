// The figures' controls: PNG export, zoom by the buttons under each figure,
// Ctrl + wheel (or a trackpad pinch) around the pointer, a double click
// back to the whole figure, and a redraw when a canvas changes size.
import { figurePng } from './plots.js';
import { zoomFigure, resetZoom } from './canvas-plot.js';
import { $, state } from './page.js';
import { canvases, schedule } from './render.js';

export function wireFigures() {
  for (const b of document.querySelectorAll('button.png'))
    b.addEventListener('click', async () => {
      const blob = await figurePng($(b.dataset.canvas), state.session);
      const url = URL.createObjectURL(blob);
      const a = Object.assign(document.createElement('a'), { href: url, download: `magcal-${b.dataset.canvas}.png` });
      document.body.append(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(url), 1000);
    });
  for (const b of document.querySelectorAll('button.zoom'))
    b.addEventListener('click', () => {
      zoomFigure($(b.dataset.canvas), Number(b.dataset.factor));
      schedule();
    });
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
  new ResizeObserver(() => schedule()).observe($('plot-raw'));
}
