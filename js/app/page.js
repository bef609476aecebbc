// What every part of the page shares: the element lookup, the preferences
// kept in localStorage, and one state object (the session shown, what is
// running, the view choices), so that each module reads the same truth.

/**
 * The element with this id in the page's own markup (a missing one is a
 * defect of the page, named here rather than as a null further on).
 * @param {string} id
 * @returns {HTMLElement}
 */
export function $(id) {
  const el = document.getElementById(id);
  if (!el) throw new Error(`page: no element #${id}`);
  return el;
}

/**
 * The element with this id, which must be of this class (an input, a
 * canvas...): a missing or a different element is a defect of the page,
 * named here rather than as an undefined property further on.
 * @template {typeof HTMLElement} C
 * @param {string} id
 * @param {C} type
 * @returns {InstanceType<C>}
 */
export function $as(id, type) {
  const el = $(id);
  if (!(el instanceof type)) throw new Error(`page: #${id} is not a ${type.name}`);
  return /** @type {InstanceType<C>} */ (el);
}

/**
 * The first element under `root` that matches `selector`, which must be of
 * this class (default: any HTMLElement); throws naming what is missing.
 * @template {typeof HTMLElement} [C=typeof HTMLElement]
 * @param {ParentNode} root
 * @param {string} selector
 * @param {C} [type]
 * @returns {InstanceType<C>}
 */
export function $within(root, selector, type) {
  const el = root.querySelector(selector);
  const cls = type ?? HTMLElement;
  if (!(el instanceof cls)) throw new Error(`page: no ${cls.name} ${selector}${el ? ` (a ${el.constructor.name})` : ''}`);
  return /** @type {InstanceType<C>} */ (el);
}

/**
 * The Source form (index.html #source-form) and its named controls.
 * @typedef {HTMLFormElement & { baud: HTMLSelectElement, delimiter: HTMLSelectElement, xcol: HTMLInputElement,
 *   ycol: HTMLInputElement, azcol: HTMLInputElement, tcol: HTMLInputElement, unit: HTMLSelectElement }} SourceForm
 */
/** @returns {SourceForm} the Source form (its controls are the page's markup: names checked by the browser tests) */
export const sourceForm = () => /** @type {SourceForm} */ ($as('source-form', HTMLFormElement));

export const prefs = {
  /** @param {string} k @param {string} d */
  get: (k, d) => { try { return localStorage.getItem(`magcal.pref.${k}`) ?? d; } catch { return d; } },
  /** @param {string} k @param {string} v */
  set: (k, v) => { try { localStorage.setItem(`magcal.pref.${k}`, v); } catch { /* private mode: not persisted */ } },
};

export const state = {
  /** @type {import('../index.d.ts').Magcal} createMagcal()'s API (set once at start). */
  magcal: /** @type {any} */ (null),
  /** @type {import('./session-internals').AppSession} (the page's view: session-internals.d.ts) */
  session: /** @type {any} */ (null),
  /** True while the restore offer is open: nothing may capture or save. */
  restorePending: false,
  /** True in a tab that does not hold the writer lock: it does not save (writer-lock.js). */
  notWriter: false,
  /** The running serial capture and simulator, if any. */
  capture: /** @type {any} */ (null),
  simulator: /** @type {any} */ (null),
  /** The running import ({cancel, adding}) and calibration ({cancel}). */
  /** @type {{cancel: () => void, adding?: boolean} | null} */
  importJob: null,
  calibrating: /** @type {any} */ (null),
  /** The azimuth highlighted in the figures (null: none). */
  focusAz: /** @type {number | null} */ (null),
  unit: prefs.get('unit', 'counts'),
};

/** Capture is blocked while the restore offer or any dialog is open. */
export const blocked = () => state.restorePending || !!document.querySelector('dialog[open]');

/** Lets the page (and an Undo) breathe between slices of a long job. */
export const yieldToPage = () => new Promise((r) => setTimeout(r, 0));
