// One tab writes the stored session: two tabs of the page saved over each
// other's capture every 300 ms. The writer holds a Web Lock for its
// lifetime; a tab that does not get it neither saves nor offers to restore
// (restoring or discarding there would fight the writer), and says so; it
// can take over ("Save this tab's session here instead"), which tells the
// other tab, by the loss of its lock, that it is no longer saved.
import { $, state } from './page.js';

const NAME = 'magcal.session.writer';
let writer = false;
/** @type {(e: unknown) => void} */
let lost = () => {};

/** True when this tab may save (always, without Web Locks: nothing to coordinate with). */
export const isWriter = () => writer;

/** Holds the lock from `request` until it is stolen; resolves to whether it was granted. */
/** @param {LockOptions} options @param {(e: unknown) => void} onLost @returns {Promise<boolean>} */
function hold(options, onLost) {
  return new Promise((granted) => {
    navigator.locks.request(NAME, options, (lock) => {
      if (!lock) {
        granted(false);
        return undefined;
      }
      writer = true;
      granted(true);
      return new Promise(() => {}); // held until the tab closes or another tab steals it
    }).catch((e) => {
      // Stolen by another tab (AbortError): this tab stops saving.
      if (writer) {
        writer = false;
        onLost(e);
      }
    });
  });
}

/**
 * Asks for the lock at start; `onLost` runs when another tab takes it.
 * @param {(e: unknown) => void} onLost
 * @returns {Promise<boolean>} whether this tab writes
 */
export async function claimWriter(onLost) {
  lost = onLost;
  if (!navigator.locks) {
    writer = true;
    return true;
  }
  return hold({ ifAvailable: true }, onLost);
}

/** Takes the lock from the other tab (its saving stops; it is told). */
export function takeOver() {
  if (!navigator.locks || writer) return Promise.resolve(true);
  return hold({ steal: true }, lost);
}

/** The save line of a tab that does not write. @param {string} text */
export function showNotWriter(text) {
  const el = $('save-status');
  el.className = 'status status-error';
  el.dataset.ok = 'false';
  el.dataset.writer = 'false';
  el.textContent = text;
  $('save-takeover').hidden = false;
  $('save-export').hidden = false;
  state.notWriter = true;
}
