// The toast under the page: a message for 8 s, or with an Undo button for
// 30 s. Only the latest action can be undone; an older one is committed
// (its `commit` runs) when a new one is offered or the time runs out.
import { $ } from './page.js';

let undoable = null;
let toastTimer = null;

/** Shows `text` with an Undo button for 30 s; `commit` runs when it can no longer be undone. */
export function offerUndo(text, undo, commit = () => {}) {
  settleUndo();
  undoable = { undo, commit };
  toast(text, true);
}

export function toast(text, withUndo = false) {
  clearTimeout(toastTimer);
  $('toast-text').textContent = text;
  $('undo').hidden = !withUndo;
  $('toast-close').hidden = false;
  $('toast').classList.add('show');
  toastTimer = setTimeout(settleUndo, withUndo ? 30000 : 8000);
}

/** Closes the toast; what could be undone stays done. */
export function settleUndo() {
  clearTimeout(toastTimer);
  if (undoable) undoable.commit();
  undoable = null;
  $('toast').classList.remove('show');
  $('toast-text').textContent = '';
  $('undo').hidden = $('toast-close').hidden = true;
}

export function doUndo() {
  const u = undoable;
  undoable = null;
  settleUndo();
  if (u) u.undo();
}
