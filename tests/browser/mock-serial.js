// Runs in the page before its scripts (page.addInitScript): replaces
// navigator.serial with a mock, because a real requestPort() never settles
// in headless Chromium. The test drives it: push() delivers byte chunks on
// the open port, disconnect() fails its stream as an unplugged USB adapter
// does ("NetworkError: The device has been lost."); device is a simulated
// magcal receiver on the port's write side (see below). relay: a test that
// has exposed window.__serialRelayWrite (page.exposeFunction) and set
// relay = true puts a real device behind the port instead (the C receiver
// in a child process, tests/browser/device-relay.mjs): what the page writes
// goes to it, and its replies come back through deliver().
(() => {
  const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
  const mock = {
    ports: [],
    /** The port most recently opened. */
    current: null,
    async push(chunks, gapMs = 0) {
      const port = mock.current;
      if (!port || !port.controller) throw new Error('mock serial: no open port');
      for (let i = 0; i < chunks.length; i++) {
        port.controller.enqueue(new Uint8Array(chunks[i]));
        // Irregular timing too: most chunks back to back, some after a pause.
        if (i % 7 === 0) await sleep(gapMs);
      }
      await sleep(20);
    },
    relay: false,
    /** The relayed device's reply bytes onto the open port (and into device.replies, as lines). */
    deliver(bytes) {
      const port = mock.current;
      const text = String.fromCharCode(...bytes);
      mock.relayed += text;
      for (let nl; (nl = mock.relayed.indexOf('\n')) >= 0;) {
        device.replies.push(mock.relayed.slice(0, nl + 1));
        mock.relayed = mock.relayed.slice(nl + 1);
      }
      port?.controller?.enqueue(new Uint8Array(bytes));
    },
    relayed: '',
    disconnect() {
      const port = mock.current;
      port.readable = null;
      port.controller.error(new DOMException('The device has been lost.', 'NetworkError'));
      port.controller = null;
    },
  };
  // A simulated device running the magcal receiver (examples/firmware, the
  // same rules): what the page writes is kept in device.written; a SET line
  // is checked (CRC-32, version, 15 fields, finite numbers, K not singular),
  // stored and acknowledged, GET reads it back; corruptNext flips one bit of
  // the next SET line on the way (line noise), so the device must refuse it.
  const TABLE = new Uint32Array(256).map((_, n) => { let c = n; for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1; return c >>> 0; });
  const crc32 = (str) => { let c = 0xffffffff; for (let i = 0; i < str.length; i++) c = TABLE[(c ^ str.charCodeAt(i)) & 0xff] ^ (c >>> 8); return ((c ^ 0xffffffff) >>> 0).toString(16).toUpperCase().padStart(8, '0'); };
  const frame = (body) => `$${body}*${crc32(body)}\n`;
  const device = {
    written: [], replies: [], dropped: [], stored: null, corruptNext: false, silent: false, dropAck: false, line: null,
    write(port, bytes) {
      for (const b of bytes) this.written.push(b);
      for (let b of bytes) {
        if (b === 0x24) { this.line = '$'; continue; }
        if (this.line === null) continue;
        if (b !== 0x0a) {
          if (this.corruptNext && this.line.length === 40 && this.line.startsWith('$MAGCAL,1,SET')) { b ^= 0x04; this.corruptNext = false; }
          this.line += String.fromCharCode(b);
          continue;
        }
        const reply = this.handle(this.line.replace(/\r$/, ''));
        this.line = null;
        // dropAck: the next ACK is lost on the way back (the calibration is stored).
        if (reply && this.dropAck && reply.includes(',ACK,')) {
          this.dropAck = false;
          this.dropped.push(reply);
          continue;
        }
        if (reply && !this.silent) {
          this.replies.push(reply);
          port.controller?.enqueue(new TextEncoder().encode(reply));
        }
      }
    },
    handle(s) {
      if (!s.startsWith('$MAGCAL,')) return null;
      if (s.length > 400) return frame('MAGCAL,1,NAK,LENGTH');
      const star = s.lastIndexOf('*');
      if (star < 0 || s.length - star !== 9) return frame('MAGCAL,1,NAK,FORMAT');
      const body = s.slice(1, star);
      if (crc32(body) !== s.slice(star + 1)) return frame('MAGCAL,1,NAK,CRC');
      const f = body.split(',');
      if (f.length < 3) return frame('MAGCAL,1,NAK,FORMAT');
      if (f[1] !== '1') return frame('MAGCAL,1,NAK,VERSION');
      if (f[2] === 'GET') return f.length !== 3 ? frame('MAGCAL,1,NAK,FORMAT') : this.stored ? frame(`MAGCAL,1,CAL,${this.stored.id},${this.stored.crc},${this.stored.values.map(String).join(',')}`) : frame('MAGCAL,1,NAK,EMPTY');
      if (f[2] !== 'SET') return frame('MAGCAL,1,NAK,VERB');
      if (f.length !== 15 || !/^[A-Za-z0-9._-]{1,32}$/.test(f[3]) || !/^[01]$/.test(f[10])) return frame('MAGCAL,1,NAK,FORMAT');
      const v = f.slice(4).map((t) => (/^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$/.test(t) ? Number(t) : NaN));
      if (v.some((x) => Number.isNaN(x))) return frame('MAGCAL,1,NAK,FORMAT');
      if (!v.every(Number.isFinite) || !(v[0] * v[3] - v[1] * v[2])) return frame('MAGCAL,1,NAK,VALUE');
      this.stored = { id: f[3], crc: s.slice(star + 1), values: v };
      return frame(`MAGCAL,1,ACK,${f[3]},${s.slice(star + 1)}`);
    },
  };
  mock.device = device;
  class MockPort extends EventTarget {
    constructor() {
      super();
      this.readable = null;
      this.controller = null;
      this.openOptions = null;
      this.closed = 0;
    }
    async open(options) {
      if (this.readable) throw new DOMException('The port is already open.', 'InvalidStateError');
      this.openOptions = options;
      this.readable = new ReadableStream({ start: (c) => { this.controller = c; } });
      this.writable = new WritableStream({
        write: async (chunk) => {
          const bytes = new Uint8Array(chunk);
          if (!mock.relay) return device.write(this, bytes);
          for (const b of bytes) device.written.push(b);
          await window.__serialRelayWrite(Array.from(bytes));
        },
      });
      mock.current = this;
    }
    async close() {
      this.closed++;
      this.readable = null;
      this.writable = null;
    }
    getInfo() {
      return { usbVendorId: 0x2341, usbProductId: 0x0043 };
    }
  }
  const serial = new EventTarget();
  serial.requestPort = async () => {
    const p = new MockPort();
    mock.ports.push(p);
    return p;
  };
  serial.getPorts = async () => mock.ports;
  Object.defineProperty(Navigator.prototype, 'serial', { get: () => serial, configurable: true });
  window.__serialMock = mock;
})();
