// Undo: the last UNDO_DEPTH actions (Redo, New session, Open, an import
// into a new session) can be undone, latest first. The toast under the page
// shows the latest with its Undo button for 30 s (a plain message for 8 s);
// after that the Capture section's "Undo: …" button still reaches every
// step. An action that falls off the stack is committed (its `commit` runs,
// e.g. a replaced session's wasm memory is freed).
import { $ } from './page.js';

export const UNDO_DEPTH = 10;
/** @type {{text: string, undo: () => void, commit: () => void}[]} */
const stack = [];
/** @type {ReturnType<typeof setTimeout> | undefined} */
let toastTimer;

function showStack() {
  const top = stack.at(-1);
  const b = $('undo-last');
  b.hidden = !top;
  if (top) b.textContent = `Undo: ${top.text.length > 60 ? `${top.text.slice(0, 57)}…` : top.text}${stack.length > 1 ? ` (${stack.length} steps)` : ''}`;
  b.dataset.depth = String(stack.length);
}

/** Shows `text` with an Undo button for 30 s; `commit` runs when the action can no longer be undone. */
/** @param {string} text @param {() => void} undo @param {() => void} [commit] */
export function offerUndo(text, undo, commit = () => {}) {
  stack.push({ text, undo, commit });
  while (stack.length > UNDO_DEPTH) stack.shift()?.commit();
  toast(text, true);
  showStack();
}

/** A message under the page (8 s), or one with Undo (30 s). @param {string} text */
export function toast(text, withUndo = false) {
  clearTimeout(toastTimer);
  $('toast-text').textContent = text;
  $('undo').hidden = !withUndo;
  $('toast-close').hidden = false;
  $('toast').classList.add('show');
  document.body.classList.add('toast-open');
  toastTimer = setTimeout(settleUndo, withUndo ? 30000 : 8000);
}

/** Closes the toast; the actions stay undoable from the Capture section. */
export function settleUndo() {
  clearTimeout(toastTimer);
  $('toast').classList.remove('show');
  document.body.classList.remove('toast-open');
  $('toast-text').textContent = '';
  $('undo').hidden = $('toast-close').hidden = true;
}

/** Undoes the latest action; the one before becomes the latest. */
export function doUndo() {
  const u = stack.pop();
  settleUndo();
  showStack();
  if (u) u.undo();
}
