// Runs in the page before its scripts (page.addInitScript): replaces
// navigator.serial with a mock, because a real requestPort() never settles
// in headless Chromium. The test drives it: push() delivers byte chunks on
// the open port, disconnect() fails its stream as an unplugged USB adapter
// does ("NetworkError: The device has been lost.").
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
    disconnect() {
      const port = mock.current;
      port.readable = null;
      port.controller.error(new DOMException('The device has been lost.', 'NetworkError'));
      port.controller = null;
    },
  };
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
      mock.current = this;
    }
    async close() {
      this.closed++;
      this.readable = null;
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
