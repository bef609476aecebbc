/**
 * Capture sessions for the `magcal` package (browser and Node): samples
 * per azimuth from Web Serial, any byte stream or a recording, live fit
 * and coverage, calibration, lossless save and restore.
 * Node-only helpers (Node readable streams, files) are in ./node.js.
 * @module magcal/capture
 */
export { CaptureSession, DEFAULT_AZIMUTHS, SESSION_DEFAULTS } from './session.js';
export { SESSION_SCHEMA, SESSION_VERSION } from './serialise.js';
export { StreamCapture } from './feed.js';
export { SerialCapture, openSerialCapture } from './serial.js';
export { autoSave, createSessionStore } from './storage.js';
export { parseRecording, replayCsv, replaySamples } from './replay.js';
export { calibrationHeader } from './export.js';

import { StreamCapture, pump } from './feed.js';

/**
 * Streams a web ReadableStream (a File's stream(), a fetch body) or any
 * async iterable of chunks into a session; the end flushes a last line
 * without a newline.
 * @param {ReadableStream<Uint8Array> | AsyncIterable<Uint8Array | string>} source
 * @param {any} session CaptureSession
 * @param {{parser?: import('../../index.d.ts').StreamParserOptions, skipPartialFirstLine?: boolean}} [options]
 * @returns {StreamCapture} `capture.done` settles when it ends
 */
export function captureFromChunks(source, session, options = {}) {
  const capture = new StreamCapture(session, { parser: options.parser, skipPartialFirstLine: options.skipPartialFirstLine ?? false });
  capture.done = pump(capture, source, { flushAtEnd: true });
  return capture;
}
