// What feeds the session live: the serial port and the simulator. The port
// is shared with the live check and Send to device: takePort() closes
// whatever reads it and givePort() gives it back to that reader.
import { connectSerial, startSimulator } from './sources.js';
import { $, state, blocked } from './page.js';
import { report } from './status.js';

const form = $('source-form');
/** The live check (set once it exists: it borrows the port through takePort). */
let live = null;
export const useLiveCheck = (l) => (live = l);

export function stopSources() {
  state.simulator?.stop();
  state.simulator = null;
  $('simulate').textContent = 'Simulate (S)';
  $('simulate').setAttribute('aria-pressed', 'false');
}

/** Streams a port (the user picks one when none is given) into the session; Disconnect follows whether it is open. */
async function captureFrom(port = null) {
  state.capture = await connectSerial(state.session, form, report, port);
  $('disconnect').disabled = !state.capture;
  state.capture?.done.then(() => ($('disconnect').disabled = true));
}

export async function doConnect() {
  if (blocked()) return;
  stopSources();
  if (state.capture && !state.capture.closed) await state.capture.close();
  try {
    await captureFrom();
  } catch (e) {
    report('error', `Could not open the port: ${e.message}`);
  }
}

export function disconnect() {
  state.capture?.close();
}

/** Set while the simulator's module loads (the first Simulate only): a second press waits for it. */
let simulatorLoading = null;

export async function toggleSimulate() {
  if (state.simulator) return stopSources();
  if (blocked() || simulatorLoading) return;
  try {
    simulatorLoading = state.magcal.loadSimulator();
    await simulatorLoading;
  } catch (e) {
    report('error', `Could not load the simulator: ${e.message}`);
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
let idlePort = null;
let resumeMode = 'none';

/** Closes whatever reads the port (capture or live check); resolves to the port or null. */
export async function takePort() {
  if (live?.running) {
    resumeMode = 'live';
    return live.stop({ resume: false });
  }
  if (state.capture && !state.capture.closed) {
    resumeMode = 'capture';
    const port = state.capture.port;
    await state.capture.close();
    $('disconnect').disabled = true;
    return port;
  }
  resumeMode = 'none';
  const p = idlePort;
  idlePort = null;
  return p;
}

/** Gives a port back to what read it before takePort(). */
export async function givePort(port) {
  const mode = resumeMode;
  resumeMode = 'none';
  idlePort = port;
  if (mode === 'live') return live.start();
  if (mode === 'capture') {
    idlePort = null;
    await captureFrom(port);
  }
}
