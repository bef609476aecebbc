// Calibrate: the selected samples of every azimuth go to the calibration
// worker (Cancel calibration stops it), and the result becomes the
// session's calibration, current unless the samples changed meanwhile.
import { labelOf } from './set-labels.js';
import { client } from '../src/worker/protocol.js';
import { $, state, blocked, yieldToPage } from './page.js';
import { plural } from './text.js';
import { setAction, showError } from './status.js';
import { schedule } from './render.js';

/**
 * One azimuth's selected turn as the worker gets it (copies: their buffers are transferred).
 * @typedef {{ azimuthDeg: number, label: string | null, x: Float64Array, y: Float64Array }} CalibrationSet
 */
/** @typedef {ReturnType<typeof client<CalibrationSet[]>>['api']} CalibrationApi */

/** @type {CalibrationApi | null} */
let calWorker = null;

/**
 * The package's calibration worker (its protocol), started from this folder
 * so the service worker serves it offline too. The sets are copies made for
 * this one call, so their buffers are transferred, not cloned: cloning
 * 800,000 samples (13 MB) was a 100-300 ms task on the page.
 * @returns {CalibrationApi}
 */
function startWorker() {
  const w = new Worker(new URL('./calibration-worker.js', import.meta.url), { type: 'module' });
  const c = client((/** @type {import('../src/worker/protocol.js').CalibrationRequest<CalibrationSet[]>} */ m) => w.postMessage(m, m.sets.flatMap((s) => [s.x.buffer, s.y.buffer])), () => w.terminate());
  w.onmessage = (e) => c.onReply(e.data);
  w.onerror = (e) => c.onFailure(e);
  return c.api;
}

/**
 * Calibrates from every azimuth, or with `subset` from those with a complete
 * turn only (a heading the rig cannot reach need not block the rest; the
 * report and the status name what was left out).
 * @param {{ subset?: boolean }} [options]
 */
export async function doCalibrate({ subset = false } = {}) {
  if (blocked() || state.calibrating || state.importJob) return;
  // What selectedSets() does, one azimuth per task (copies of 100,000
  // samples each are a few ms apiece; all at once they were one long task).
  const s = state.session;
  const missing = subset ? s.missingAzimuths() : [];
  const use = s.azimuthsDeg.filter((a) => !missing.includes(a));
  if (subset && use.length < 2) return setAction('Calibrating from a subset needs at least two azimuths with a complete turn.', 'error');
  if (!subset && s.missingAzimuths().length) {
    try {
      s.selectedSets();
    } catch (e) {
      return showError(e);
    }
  }
  state.calibrating = { cancel: () => {} };
  const rev = s.revision;
  /** @type {CalibrationSet[]} */
  const sets = [];
  for (const a of use) {
    // A set known by a name only is calibrated as the core does: heading unknown, the name in the report.
    const label = labelOf(s, a);
    // Every azimuth used has a complete turn (selectedSets() or missingAzimuths() above), so a selection.
    const turn = /** @type {{ x: Float64Array, y: Float64Array }} */ (/** @type {import('./session-internals').SessionSet} */ (s.sets.get(a)).selected());
    sets.push({ azimuthDeg: label === null ? a : NaN, label, ...turn });
    await yieldToPage();
  }
  if (s !== state.session) return void (state.calibrating = null);
  const n = sets.reduce((a, x) => a + x.x.length, 0);
  performance.mark('calibrate:sets');
  let cancel = () => {};
  /** @type {Promise<never>} */
  const cancelled = new Promise((_, reject) => (cancel = () => reject(Object.assign(new Error('cancelled'), { cancelled: true }))));
  state.calibrating = { cancel };
  $('calibrate-stop').hidden = false;
  setAction(`Calibrating from ${plural(n, 'sample')}…`, 'ok');
  schedule();
  try {
    let cal;
    try {
      calWorker ??= startWorker();
    } catch {
      calWorker = null;
    }
    if (calWorker) cal = await Promise.race([calWorker.calibrate(sets, s.options.calibrateOptions), cancelled]);
    else cal = s.magcal.calibrate(sets, s.options.calibrateOptions);
    performance.mark('calibrate:result');
    if (s !== state.session) return;
    const current = s.revision === rev;
    s.calibration = cal;
    s.changed('calibrated');
    s.calibrationRevision = current ? s.revision : rev;
    s.emit('calibrated', { calibration: cal });
    setAction(missing.length ? `Calibrated from ${plural(n, 'sample')} at ${use.length} of ${plural(s.azimuthsDeg.length, 'azimuth')}, without ${missing.map((a) => `${a}°`).join(', ')} (no complete turn there).`
      : `Calibrated from ${plural(n, 'sample')} at ${plural(s.azimuthsDeg.length, 'azimuth')}.`, missing.length ? 'warn' : 'ok', 'calibration');
    $('report').scrollIntoView({ block: 'nearest' });
  } catch (e) {
    if (/** @type {{ cancelled?: boolean }} */ (e).cancelled) {
      calWorker?.terminate();
      calWorker = null;
      setAction('Calibration cancelled.', 'warn');
    } else showError(e);
  } finally {
    state.calibrating = null;
    $('calibrate-stop').hidden = true;
    schedule();
  }
}

export const cancelCalibration = () => state.calibrating?.cancel();
