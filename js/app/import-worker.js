// Module worker: parses a recorded file off the main thread, with progress
// and cancel. Request {file, parser, maxSamples}; replies {type: 'progress',
// done, total, samples} then {type: 'done', result} (columns transferred).
// {type: 'cancel'} stops it between chunks.
import { createMagcal } from '../src/index.web.js';
import { parseFile } from './parse-file.js';

const api = createMagcal({ simulator: 'onDemand' });  // it only parses
let cancelled = false;
let lastPost = 0;

self.onmessage = async (e) => {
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
        self.postMessage({ type: 'progress', done, total, samples });
      },
    });
    self.postMessage({ type: 'done', result }, Object.values(result.columns).map((a) => a.buffer));
  } catch (err) {
    self.postMessage({ type: 'done', result: null, error: String(err?.message ?? err) });
  }
};
