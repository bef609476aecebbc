// What feeds the session live: the serial port and the simulator. The port
// is shared with the live check and Send to device: takePort() closes
// whatever reads it and givePort() gives it back to that reader.
import { connectSerial, startSimulator } from './sources.js';
import { $, $as, sourceForm, state, blocked } from './page.js';
import { report } from './status.js';

/** @typedef {import('./device-send.js').SerialPortLink} SerialPortLink */
/**
 * The live check as the port's owners see it (live-check.js createLiveCheck).
 * @typedef {{ readonly running: boolean, start(): Promise<void>, stop(options?: { resume?: boolean }): Promise<SerialPortLink | null> }} LiveCheck
 */

const form = sourceForm();
/** The live check (set once it exists: it borrows the port through takePort). @type {LiveCheck | null} */
let live = null;
export const useLiveCheck = (/** @type {LiveCheck} */ l) => (live = l);

export function stopSources() {
  state.simulator?.stop();
  state.simulator = null;
  $('simulate').textContent = 'Simulate (S)';
  $('simulate').setAttribute('aria-pressed', 'false');
}

/**
 * Streams a port (the user picks one when none is given) into the session; Disconnect follows whether it is open.
 * @param {SerialPortLink | null} [port]
 */
async function captureFrom(port = null) {
  state.capture = await connectSerial(state.session, form, report, port);
  // With "Stop at a full turn" the turn is looked for after every chunk
  // (the session's own check runs every 25 samples and 100 ms: a fast
  // device would run past the turn).
  state.capture?.addEventListener('data', () => {
    const s = state.session;
    if ($as('stop-at-turn', HTMLInputElement).checked && !state.capture?.paused && s.sets.has(s.currentAzimuthDeg)) s.updateCoverage(s.set(s.currentAzimuthDeg), true);
  });
  pausedFor = '';
  $('pause').textContent = 'Pause recording';
  $('pause').setAttribute('aria-pressed', 'false');
  $as('disconnect', HTMLButtonElement).disabled = $as('pause', HTMLButtonElement).disabled = !state.capture;
  state.capture?.done.then(() => ($as('disconnect', HTMLButtonElement).disabled = $as('pause', HTMLButtonElement).disabled = true));
}

export async function doConnect() {
  if (blocked()) return;
  stopSources();
  if (state.capture && !state.capture.closed) await state.capture.close();
  try {
    await captureFrom();
  } catch (e) {
    report('error', `Could not open the port: ${/** @type {Error} */ (e).message}`);
  }
}

export function disconnect() {
  state.capture?.close();
}

/** Set while the simulator's module loads (the first Simulate only): a second press waits for it. */
/** @type {Promise<void> | null} */
let simulatorLoading = null;

export async function toggleSimulate() {
  if (state.simulator) return stopSources();
  if (blocked() || simulatorLoading) return;
  try {
    simulatorLoading = state.magcal.loadSimulator();
    await simulatorLoading;
  } catch (e) {
    report('error', `Could not load the simulator: ${/** @type {Error} */ (e).message}`);
    return;
  } finally {
    simulatorLoading = null;
  }
  if (state.simulator || blocked()) return;
  state.simulator = startSimulator(state.magcal, state.session, report);
  $('simulate').textContent = 'Stop simulating (S)';
  $('simulate').setAttribute('aria-pressed', 'true');
}

/** A port no one reads (given back by the live check or Send while nothing else ran). */
/** @type {SerialPortLink | null} */
let idlePort = null;
/** @type {'none' | 'live' | 'capture'} */
let resumeMode = 'none';

/** Closes whatever reads the port (capture or live check); resolves to the port or null. @returns {Promise<SerialPortLink | null>} */
export async function takePort() {
  if (live?.running) {
    resumeMode = 'live';
    return live.stop({ resume: false });
  }
  if (state.capture && !state.capture.closed) {
    resumeMode = 'capture';
    const port = state.capture.port;
    // Its close is a loan, not the end of the port: the status says so (sources.js).
    state.capture.lent = true;
    await state.capture.close();
    $as('disconnect', HTMLButtonElement).disabled = true;
    return port;
  }
  resumeMode = 'none';
  const p = idlePort;
  idlePort = null;
  return p;
}

/** Gives a port back to what read it before takePort(). @param {SerialPortLink} port @returns {Promise<void>} */
export async function givePort(port) {
  const mode = resumeMode;
  resumeMode = 'none';
  idlePort = port;
  if (mode === 'live') return /** @type {LiveCheck} */ (live).start(); // 'live': taken from the running check
  if (mode === 'capture') {
    idlePort = null;
    await captureFrom(port);
  }
}

/** Why the capture is paused: 'turn' (a full turn at the current azimuth), 'user' (Pause), or ''. @type {'' | 'turn' | 'user'} */
let pausedFor = '';

/** @param {boolean} on @param {'' | 'turn' | 'user'} why */
function setPaused(on, why) {
  const c = state.capture;
  if (!c || c.closed) return;
  c.paused = on;
  pausedFor = on ? why : '';
  if (on) c.pausedSamples = 0;
  $('pause').textContent = on ? 'Resume recording' : 'Pause recording';
  $('pause').setAttribute('aria-pressed', String(on));
}

/** After a full turn at the current azimuth, with "Stop at a full turn" on: the port is read but not recorded. @param {number} az */
export function pauseAtTurn(az) {
  if (!$as('stop-at-turn', HTMLInputElement).checked || !state.capture || state.capture.closed || state.capture.paused) return;
  setPaused(true, 'turn');
  report('warn', `Recording paused: a full turn at ${az}° is complete. What the device sends now is read but not recorded; press N for the next azimuth (recording resumes there) or Resume recording.`, 'paused');
}

/** A new azimuth: a capture paused at the previous one's full turn records again. @param {number} az */
export function resumeAfterTurn(az) {
  if (pausedFor !== 'turn' || !state.capture?.paused) return;
  const skipped = state.capture.pausedSamples;
  setPaused(false, '');
  report('ok', `Recording at ${az}°; ${skipped} sample${skipped === 1 ? '' : 's'} read while paused ${skipped === 1 ? 'was' : 'were'} not recorded.`, 'recording');
}

/** The Pause / Resume button. */
export function togglePause() {
  const c = state.capture;
  if (!c || c.closed) return;
  if (c.paused) {
    const skipped = c.pausedSamples;
    setPaused(false, '');
    report('ok', `Recording at ${state.session.currentAzimuthDeg}° again; ${skipped} sample${skipped === 1 ? '' : 's'} read while paused ${skipped === 1 ? 'was' : 'were'} not recorded.`, 'recording');
  } else {
    setPaused(true, 'user');
    report('warn', 'Recording paused: the port is read but nothing is recorded until Resume recording.', 'paused');
  }
}
