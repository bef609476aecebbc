// "Send to device": writes the calibration over the open serial port with
// the package's encoder (js/src/device, docs/device-protocol.md), waits for
// the device's ACK or NAK, reads the calibration back and compares it. The
// port is borrowed from the capture (or the live check) and given back.
// The device module (the core's encoder) is imported when the dialog opens
// (device-lazy.js), not at page start.
import { loadDevice } from './device-lazy.js';

/** @typedef {import('../device.d.ts').DeviceCalibration} DeviceCalibration */
/** @typedef {typeof import('../src/device/index.js')} DeviceModule */
/** @typedef {{ write: (bytes: Uint8Array) => Promise<void>, lines: InstanceType<DeviceModule['LineQueue']> }} Link */
/** @typedef {Awaited<ReturnType<DeviceModule['readCalibration']>>} HeldCalibration */
/**
 * The part of a Web Serial SerialPort an exchange uses.
 * @typedef {{ open(options: { baudRate: number }): Promise<void>, close(): Promise<void>,
 *   readable: ReadableStream<Uint8Array> | null, writable: WritableStream<Uint8Array> | null }} SerialPortLink
 */

const FIELD_NAMES = ['K00', 'K01', 'K10', 'K11', 'b0', 'b1', 'azimuth offset (0/1)', 'm0', 'm1', 'n0', 'n1'];

/** @param {unknown} s */
const esc = (s) => String(s).replace(/[&<>"]/g, (c) => (/** @type {Record<string, string>} */ ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }))[c]);
/** @param {Uint8Array} b */
const hex = (b) => Array.from(b, (v) => v.toString(16).padStart(2, '0')).join(' ');

/**
 * Runs `fn(link)` on a Web Serial port opened for it: link.write() writes
 * bytes, link.lines receives what the device sends. The port is closed after.
 * @template T
 * @param {SerialPortLink} port @param {number} baudRate @param {(link: Link) => Promise<T>} fn
 * @returns {Promise<T>}
 */
export async function withSerialLink(port, baudRate, fn) {
  try {
    await port.open({ baudRate });
  } catch (e) {
    if (/** @type {{ name?: unknown } | null | undefined} */ (e)?.name !== 'InvalidStateError') throw e;
  }
  if (!port.writable) throw new Error('the port cannot be written to');
  const { LineQueue } = await loadDevice();
  // Open and writable: readable is there too (Web Serial sets both on open).
  const reader = /** @type {ReadableStream<Uint8Array>} */ (port.readable).getReader();
  const writer = port.writable.getWriter();
  const lines = new LineQueue();
  const pump = (async () => {
    try {
      for (;;) {
        const { value, done } = await reader.read();
        if (done) break;
        if (value) lines.push(value);
      }
    } catch { /* cancelled or lost: the exchange times out */ }
  })();
  try {
    return await fn({ write: (b) => writer.write(b), lines });
  } finally {
    await reader.cancel().catch(() => {});
    await pump;
    try { reader.releaseLock(); } catch { /* released */ }
    try { writer.releaseLock(); } catch { /* released */ }
    await port.close().catch(() => {});
  }
}

/**
 * The page's element lookup (page.js $: throws naming a missing element).
 * @typedef {(id: string) => HTMLElement} Lookup
 */
/** @typedef {{ $: Lookup, cal: () => DeviceCalibration, idOf: () => string, dev: DeviceModule | null }} Dialog */

/**
 * The element with this id, of this class (throws naming it otherwise).
 * @template {typeof HTMLElement} C
 * @param {Lookup} $ @param {string} id @param {C} type
 * @returns {InstanceType<C>}
 */
function elementAs($, id, type) {
  const el = $(id);
  if (!(el instanceof type)) throw new Error(`device-send: #${id} is not a ${type.name}`);
  return /** @type {InstanceType<C>} */ (el);
}
const input = (/** @type {Lookup} */ $, /** @type {string} */ id) => elementAs($, id, HTMLInputElement);
const select = (/** @type {Lookup} */ $, /** @type {string} */ id) => elementAs($, id, HTMLSelectElement);
const button = (/** @type {Lookup} */ $, /** @type {string} */ id) => elementAs($, id, HTMLButtonElement);
const dialog = (/** @type {Lookup} */ $, /** @type {string} */ id) => elementAs($, id, HTMLDialogElement);

/** The packet the dialog would send, or why it cannot. @param {Dialog} d */
function preview(d) {
  const { $ } = d;
  const c = d.cal();
  const out = $('send-packet');
  if (!d.dev) return; // loaded when the dialog opened (openDialog)
  const { encodeSet, encodeMotionCal } = d.dev;
  try {
    if (select($, 'send-encoding').value === 'motioncal') {
      const mc = encodeMotionCal(c);
      out.textContent = `${hex(mc.bytes)}\n(68 bytes; rotation left out of the symmetric soft iron: ${mc.droppedRotationDeg.toFixed(4)}°)`;
    } else out.textContent = encodeSet(c, { id: d.idOf() }).line;
    button($, 'send-go').disabled = false;
    $('send-problem').textContent = '';
  } catch (e) {
    out.textContent = '';
    button($, 'send-go').disabled = true;
    $('send-problem').textContent = /** @type {Error} */ (e).message;
  }
}

/** @param {Dialog} d */
async function openDialog(d) {
  const { $ } = d;
  d.dev = await loadDevice();
  const c = d.cal();
  if (!c) return;
  input($, 'send-id').placeholder = d.dev.calibrationId(c);
  $('send-result').textContent = '';
  $('send-result').className = 'status';
  $('send-compare').innerHTML = '';
  $('send-go').textContent = 'Send';
  delete $('send-dialog').dataset.outcome;
  delete $('send-dialog').dataset.step;
  preview(d);
  dialog($, 'send-dialog').showModal();
  $('send-go').focus();
}

/**
 * A port for an exchange: the one the capture or live check reads (taken
 * from it and given back), else one the user picks now. Sending or reading
 * back never starts a recording.
 * @param {SendEnv} env
 * @returns {Promise<SerialPortLink>}
 */
async function portForExchange(env) {
  let port = await env.takePort();
  if (port) return port;
  if (!('serial' in navigator)) throw new Error('this browser has no Web Serial API (use Chromium or Chrome)');
  const serial = /** @type {{ requestPort(): Promise<SerialPortLink> }} */ (navigator.serial);
  port = await serial.requestPort().catch((/** @type {Error} */ e) => { throw new Error(`no port chosen (${e.message})`); });
  return port;
}

/**
 * The device's calibration beside the one to send (null: nothing to compare).
 * @param {Lookup} $ @param {HeldCalibration | null} held @param {ReturnType<DeviceModule['encodeSet']> | null} set
 */
function showCompare($, held, set) {
  const el = $('send-compare');
  if (!held) {
    el.innerHTML = '';
    return;
  }
  if (!held.ok || held.empty) {
    el.innerHTML = `<p>${esc(held.message[0].toUpperCase() + held.message.slice(1))}.</p>`;
    return;
  }
  const values = /** @type {number[]} */ (held.values); // read and not empty: the device's numbers
  const want = set ? set.line.slice(1, set.line.lastIndexOf('*')).split(',').slice(4).map(Number) : null;
  el.innerHTML = `<table class="preview" id="send-compare-table"><caption>On the device now${set ? ' and what Send writes' : ''}</caption>` +
    `<thead><tr><th scope="col">value</th><th scope="col">on the device (${esc(held.id)})</th>${set ? `<th scope="col">new (${esc(set.id)})</th>` : ''}</tr></thead><tbody>` +
    FIELD_NAMES.map((n, i) => `<tr><th scope="row">${esc(n)}</th><td>${values[i]}</td>${want ? `<td class="${want[i] === values[i] ? '' : 'used'}">${want[i]}</td>` : ''}</tr>`).join('') + '</tbody></table>';
}

/**
 * The dialog. `env`: {$, getSession, takePort, givePort, baudRate, focusBack}.
 * Each attempt is kept in `history` (sent bytes, outcome) for the page's tests.
 * @typedef {{ $: Lookup, getSession: () => { calibration: DeviceCalibration | null },
 *   takePort: () => Promise<SerialPortLink | null>, givePort: (port: SerialPortLink) => Promise<void>,
 *   baudRate: () => number, focusBack: () => void }} SendEnv
 * @typedef {{ ok: boolean, code: string | null, message: string, sent: number[], stage?: string, id?: string | null, ackLost?: boolean }} Attempt
 * @param {SendEnv} env
 */
export function createSendDialog(env) {
  const { $ } = env;
  const history = /** @type {Attempt[]} */ ([]);
  let sending = false;

  const cal = () => /** @type {DeviceCalibration} */ (env.getSession().calibration); // the dialog opens only with one (openDialog)
  /** @type {Dialog} */
  const d = { $, cal, idOf: () => (input($, 'send-id').value.trim() || (d.dev ? d.dev.calibrationId(cal()) : '')), dev: null };

  /**
   * Runs `fn(link)` on a borrowed port, shows errors in the dialog, gives the port back.
   * @template T @param {string} busyText @param {(link: Link) => Promise<T>} fn @returns {Promise<T | null>}
   */
  async function exchange(busyText, fn) {
    if (sending) return null;
    sending = true;
    for (const id of ['send-go', 'send-read']) button($, id).disabled = true;
    const result = $('send-result');
    result.className = 'status';
    result.textContent = busyText;
    let port = null;
    try {
      port = await portForExchange(env);
      return await withSerialLink(port, env.baudRate(), fn);
    } catch (e) {
      history.push({ ok: false, code: 'ERROR', message: /** @type {Error} */ (e).message, sent: [] });
      result.textContent = `Not sent: ${/** @type {Error} */ (e).message}`;
      result.className = 'status status-error';
      $('send-dialog').dataset.outcome = 'failed-ERROR';
      return null;
    } finally {
      if (port) await env.givePort(port);
      sending = false;
      for (const id of ['send-go', 'send-read']) button($, id).disabled = false;
    }
  }


  /** Reads back what the device holds, changing nothing. */
  async function readBack() {
    const { readCalibration } = d.dev ?? await loadDevice();
    const held = await exchange('Reading the device\'s calibration…', (link) => readCalibration(link, { timeoutMs: 2000 }));
    if (!held) return;
    showCompare($, held, null);
    $('send-result').textContent = held.ok ? `Read back: ${held.message}.` : `Could not read the device's calibration: ${held.message}.`;
    $('send-result').className = `status ${held.ok ? 'status-ok' : 'status-error'}`;
    $('send-dialog').dataset.outcome = held.ok ? (held.empty ? 'read-empty' : 'read') : 'read-failed';
  }

  /**
   * Send: with the magcal encoding the device's calibration is read first;
   * one that differs is shown beside the new one and replaced only when the
   * user confirms (a second press, "Replace it").
   */
  async function send() {
    d.dev ??= await loadDevice();
    const { encodeSet, readCalibration, sendCalibration } = d.dev;
    const encoding = /** @type {'magcal' | 'motioncal'} */ (select($, 'send-encoding').value);
    const confirmed = $('send-dialog').dataset.step === 'confirm';
    delete $('send-dialog').dataset.step;
    $('send-go').textContent = 'Send';
    const set = encoding === 'magcal' ? encodeSet(cal(), { id: d.idOf() }) : null;
    const r = await exchange('Sending…', async (link) => {
      if (set && !confirmed) {
        const held = await readCalibration(link, { timeoutMs: 2000 });
        const same = held.ok && !held.empty && held.crc === set.crc && held.id === set.id;
        if (held.ok && !held.empty && !same) return { ask: held };
        if (!held.ok) return { ask: held };
      }
      return sendCalibration(link, cal(), { id: set ? set.id : undefined, encoding, timeoutMs: 2000 });
    });
    if (!r) return;
    const result = $('send-result');
    if ('ask' in r) {
      showCompare($, r.ask, set);
      $('send-dialog').dataset.step = 'confirm';
      $('send-dialog').dataset.outcome = 'confirm';
      $('send-go').textContent = 'Replace it on the device';
      result.textContent = r.ask.ok ? `The device holds ${r.ask.id}: it will be overwritten. Compare, then press "Replace it on the device" (or Close to keep it).`
        : `The device's calibration could not be read (${r.ask.message}): press "Replace it on the device" to send anyway.`;
      result.className = 'status status-warn';
      return;
    }
    history.push({ ok: r.ok, code: r.code ?? null, stage: r.stage, message: r.message, sent: Array.from(r.sent), id: r.id ?? null, ackLost: !!r.ackLost });
    result.textContent = r.ok ? `${r.message[0].toUpperCase()}${r.message.slice(1)}.` : `Not stored: ${r.message}.`;
    result.className = `status ${r.ok ? 'status-ok' : 'status-error'}`;
    $('send-dialog').dataset.outcome = r.ok ? (r.ackLost ? 'ok-ack-lost' : 'ok') : `failed-${r.code}`;
  }

  $('send-encoding').addEventListener('change', () => preview(d));
  $('send-id').addEventListener('input', () => preview(d));
  $('send-go').addEventListener('click', () => send());
  $('send-read').addEventListener('click', () => readBack());
  $('send-close').addEventListener('click', () => {
    dialog($, 'send-dialog').close();
    env.focusBack();
  });
  $('send-dialog').addEventListener('cancel', () => setTimeout(env.focusBack));
  return { open: () => openDialog(d), send, readBack, history, esc };
}
