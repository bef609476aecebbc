// "Send to device": writes the calibration over the open serial port with
// the package's encoder (js/src/device, docs/device-protocol.md), waits for
// the device's ACK or NAK, reads the calibration back and compares it. The
// port is borrowed from the capture (or the live check) and given back.
import { encodeSet, encodeMotionCal, calibrationId, sendCalibration, LineQueue } from '../src/device/index.js';

const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
const hex = (b) => Array.from(b, (v) => v.toString(16).padStart(2, '0')).join(' ');

/**
 * Runs `fn(link)` on a Web Serial port opened for it: link.write() writes
 * bytes, link.lines receives what the device sends. The port is closed after.
 */
export async function withSerialLink(port, baudRate, fn) {
  try {
    await port.open({ baudRate });
  } catch (e) {
    if (e?.name !== 'InvalidStateError') throw e;
  }
  if (!port.writable) throw new Error('the port cannot be written to');
  const reader = port.readable.getReader();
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
 * The dialog. `env`: {$, getSession, takePort, givePort, baudRate, focusBack}.
 * Each attempt is kept in `history` (sent bytes, outcome) for the page's tests.
 */
export function createSendDialog(env) {
  const { $ } = env;
  const history = [];
  let sending = false;

  const cal = () => env.getSession().calibration;
  const idOf = () => ($('send-id').value.trim() || calibrationId(cal()));

  function preview() {
    const c = cal();
    const out = $('send-packet');
    try {
      if ($('send-encoding').value === 'motioncal') {
        const mc = encodeMotionCal(c);
        out.textContent = `${hex(mc.bytes)}\n(68 bytes; rotation left out of the symmetric soft iron: ${mc.droppedRotationDeg.toFixed(4)}°)`;
      } else out.textContent = encodeSet(c, { id: idOf() }).line;
      $('send-go').disabled = false;
      $('send-problem').textContent = '';
    } catch (e) {
      out.textContent = '';
      $('send-go').disabled = true;
      $('send-problem').textContent = e.message;
    }
  }

  function open() {
    const c = cal();
    if (!c) return;
    $('send-id').placeholder = calibrationId(c);
    $('send-result').textContent = '';
    $('send-result').className = 'status';
    delete $('send-dialog').dataset.outcome;
    preview();
    $('send-dialog').showModal();
    $('send-go').focus();
  }

  async function send() {
    if (sending) return;
    sending = true;
    $('send-go').disabled = true;
    const result = $('send-result');
    result.className = 'status';
    result.textContent = 'Sending…';
    const encoding = $('send-encoding').value;
    let port = null;
    try {
      port = await env.takePort();
      if (!port) throw new Error('no serial port is connected: connect the device first (Connect serial)');
      const r = await withSerialLink(port, env.baudRate(), (link) => sendCalibration(link, cal(), { id: encoding === 'magcal' ? idOf() : undefined, encoding, timeoutMs: 2000 }));
      history.push({ ok: r.ok, code: r.code ?? null, stage: r.stage, message: r.message, sent: Array.from(r.sent), id: r.id ?? null });
      result.textContent = r.ok ? `${r.message}.` : `Not stored: ${r.message}.`;
      result.className = `status ${r.ok ? 'status-ok' : 'status-error'}`;
      $('send-dialog').dataset.outcome = r.ok ? 'ok' : `failed-${r.code}`;
    } catch (e) {
      history.push({ ok: false, code: 'ERROR', message: e.message, sent: [] });
      result.textContent = `Not sent: ${e.message}`;
      result.className = 'status status-error';
      $('send-dialog').dataset.outcome = 'failed-ERROR';
    } finally {
      if (port) await env.givePort(port);
      sending = false;
      $('send-go').disabled = false;
    }
  }

  $('send-encoding').addEventListener('change', preview);
  $('send-id').addEventListener('input', preview);
  $('send-go').addEventListener('click', () => send());
  $('send-close').addEventListener('click', () => {
    $('send-dialog').close();
    env.focusBack();
  });
  $('send-dialog').addEventListener('cancel', () => setTimeout(env.focusBack));
  return { open, send, history, esc };
}
