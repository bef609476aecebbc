// Size budget of the web payload: .wasm + ES6 glue, gzip -9. The budget sits
// a little above the current size (docs/performance.md), so that growth is a
// decision: raise it only on purpose.
import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { gzipSync } from 'node:zlib';

// Raised on purpose from 180,000 to 195,000: fast_float's correctly rounded,
// locale-free number reading costs 8.8 KB gzip (its table of powers of five,
// measured against strtod in the same build), and the hostile-input rules
// (line accounting, checksums, calibration validation, limits, the set
// grouper) about 8 KB more; 191,231 bytes when raised.
// Raised on purpose from 195,000 to 225,000 (221,164 B when raised): the
// device line formats, labels, turn splitting and row/time selection of the
// parser, the error prediction and the curve-aware saturation test, the
// batched apply/tracker/live-fit entry points and the core's text report all
// landed in one round (issues 12, 13, 18, 14) without a per-function
// accounting (the release build strips names); moving the simulator and the
// evaluation into a module loaded on demand (issue 13) is what is left.
const BUDGET_GZIP_BYTES = 225_000;

test(`wasm + glue gzipped stay within ${BUDGET_GZIP_BYTES} bytes`, (t) => {
  const size = (f) => {
    const raw = readFileSync(new URL(`../dist/${f}`, import.meta.url));
    return { raw: raw.length, gzip: gzipSync(raw, { level: 9 }).length };
  };
  const wasm = size('magcal_wasm.wasm');
  const glue = size('magcal_wasm.mjs');
  const total = wasm.gzip + glue.gzip;
  t.diagnostic(`wasm ${wasm.raw} B (gzip ${wasm.gzip} B), glue ${glue.raw} B (gzip ${glue.gzip} B), total gzip ${total} B`);
  assert.ok(total <= BUDGET_GZIP_BYTES, `gzipped total ${total} B exceeds the budget ${BUDGET_GZIP_BYTES} B`);
});
