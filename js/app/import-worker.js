// Module worker: parses a recorded file off the main thread, with progress
// and cancel. Request {file, parser, maxSamples}; replies {type: 'progress',
// done, total, samples} then {type: 'done', result} (columns transferred).
// {type: 'cancel'} stops it between chunks.
import { createMagcal } from '../src/index.web.js';
import { parseFile } from './parse-file.js';

/**
 * One request: parse this file, or stop the one being parsed.
 * @typedef {{ type: 'cancel' } | { type?: undefined, file: Blob, parser: import('../index.d.ts').StreamParserOptions, maxSamples: number }} ImportRequest
 */
/** The worker's global scope, as used here (lib.dom types `self` as a Window). */
const scope = /** @type {{ postMessage(message: unknown, transfer?: Transferable[]): void }} */ (/** @type {unknown} */ (self));

const api = createMagcal({ simulator: 'onDemand' });  // it only parses
let cancelled = false;
let lastPost = 0;

self.onmessage = async (/** @type {MessageEvent<ImportRequest>} */ e) => {
  const msg = e.data;
  if (msg.type === 'cancel') {
    cancelled = true;
    return;
  }
  cancelled = false;
  try {
    const magcal = await api;
    const result = await parseFile(magcal, msg.file, { parser: msg.parser, maxSamples: msg.maxSamples }, {
      cancelled: () => cancelled,
      // A cancel message is only seen between chunks: let it in.
      yieldEvery: () => new Promise((r) => setTimeout(r, 0)),
      progress: (done, total, samples) => {
        const now = performance.now();
        if (now - lastPost < 50 && done < total) return;
        lastPost = now;
        scope.postMessage({ type: 'progress', done, total, samples });
      },
    });
    scope.postMessage({ type: 'done', result }, Object.values(result.columns).map((a) => a.buffer));
  } catch (err) {
    scope.postMessage({ type: 'done', result: null, error: String(/** @type {{ message?: unknown } | null | undefined} */ (err)?.message ?? err) });
  }
};
