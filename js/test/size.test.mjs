// Size budgets of the web payload, gzip -9. A page loads the main module
// (magcal_wasm.wasm + its ES6 glue) at start; the simulator's module
// (magcal_sim.mjs, its wasm inlined) only when it simulates. Each budget sits
// a little above the current size (docs/performance.md, "Size of the web
// payload"), so that growth is a decision: raise it only on purpose.
import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { gzipSync } from 'node:zlib';

// History of the single-module budget: 180,000 B; 195,000 B for fast_float
// (8.8 KB) and the hostile-input rules; 225,000 B (221,164 B) when the device
// line formats, error prediction, batched entry points and the core's text
// report landed (issues 12, 13, 18, 14).
// Issue 13: the simulator left the main module (-10,252 B gzip -9 with the
// core of the day: 239,507 B as one module, 229,255 B main), then the wasm
// build gained LTO (-9.2 KB: 230,028 -> 220,805 B, same bits, no slower).
// Issue 14: describe() (the core's tables for the build) moved to the
// simulator's module and report fields stopped copying strings: main
// 223,258 -> 214,896 B, simulator 39,068 -> 46,805 B (Node's zlib).
// Issue 18: the joint fit's centre models (the azimuth-offset refit, the
// centre-drift refit and their shared dense solver) added 39 KB of code:
// main 218,313 -> 233,480 B, simulator (the report tables of describe())
// 46,805 -> 47,595 B (docs/performance.md, "The centre models"); then the
// simulator's draws left libm (core/src/util/portable_math.hpp): 43,679 B.
// Issue 26: the simulator's six departures from the calibration's model
// (coloured noise, wobble, pauses, distortion, temperature drift, x/y
// skew) and their range checks: 46,327 B; the centre-drift model's
// held-out check, the residuals' correlation, the tracker's gate and their
// report fields: main 233,480 -> 240,561 B; the turn splitter's partition,
// ISO 8601 time stamps, the unselected line count and the
// parser's reference column: main 248,744 B (Node's zlib).
// Issue 27: verify() moved from pure JS into the core. In the main module it
// cost 26.6 KB (-O3), so it went to the module loaded on demand: simulator
// module 46,865 -> 102,816 B (verify with its text and JSON, and dlmalloc
// for calloc), the main module +535 B (the parser's reference column),
// while the page's js/src/verify.js went 3,902 -> 1,247 B. Then verify's
// deviation correction: the module loaded on demand 102,816 -> 112,100 B.
// Issue 31: the main module links emmalloc (the simulator's module keeps
// dlmalloc for verify's calloc) and its function names went to a separate
// symbol file: 248,744 -> 244,682 B (same bits). The roll correction stored
// in a calibration (issue 27: its checks, the lag-removed fit, the
// corrected calibration): the module loaded on demand 115,821 B.
// Issue 28: grouping by azimuth went from JS into the core's SetGrouper,
// in the main module (calibrating a capture needs it, and the module loaded
// on demand is no longer loaded at start): main 244,682 -> 249,031 B with
// the roll correction's checks and the page's additions; the module loaded
// on demand 115,858 B.
// Issue 27 (the device half): the device protocol's module (the core's
// encoder, wasm/bind_device.cpp, its wasm inlined) loaded by magcal/device:
// 70,650 B (scripts/build-wasm.sh: the core at -O3 with LTO, linked -Oz;
// 63,862 B with the three files compiled -Oz by hand); the main module
// 249,031 -> 249,024 B, the simulator's 115,858 -> 115,900 B.
// Issue 27, verify's order choice with order 0 (no correction) first and
// its reason, and the held-out RMS by order in the text when none is fitted:
// the module loaded on demand 116,759 -> 117,207 B (the main module and
// the device's unchanged).
// Issue 32: calibrate() and calibrateMany() through one binding over the
// core's calibrate_many (magcal/calibrate_many.hpp, one job in wasm):
// main 249,368 -> 249,966 B (the binding's per-unit reading and the
// results vector; a first version, results pushed back, was 250,977 B).
// Issue 28, one shortest-number text in the core (magcal::number_text, the
// CLI's summaries and the option table's messages, over the device
// protocol's digits): main 249,368 -> 250,086 B with issue 27's order-0
// rule (the option table's own %g search was smaller than the shortest
// digits with their neighbour check); with issue 32's above, 250,662 B (budget 251,000 B).
// Issues 31 and 28 (the main module must not grow; under 200,000 B wanted),
// measured per area by scripts/wasm-size-by-area.py: the wasm build without
// RTTI (the std::function lambdas' type names and __dynamic_cast left) and
// the core's cold files and the bindings compiled -Oz (LTO keeps it per
// function; the fits, the parser's per-line code and the tracker stay -O3):
// main 250,662 -> 244,049 B, simulator 117,207 -> 115,090 B, device
// protocol 70,159 -> 66,511 B. The budgets were lowered to just above
// those sizes, so that the bytes won stay won. Issue 27's rule that one turn
// at one heading gets no correction (verify's turn count and its reason, in
// the on-demand module): simulator 115,090 -> 115,816 B, budget 116,000 B.
// Budgets: the sizes when set plus a little. The 150 KiB target of issue 13
// and the 200,000 B of issue 31 are not reached (docs/performance.md, "The
// main module by area", says where the bytes are and what is left).
const MAIN_BUDGET_GZIP_BYTES = 244_500;
const SIM_BUDGET_GZIP_BYTES = 116_000;
const BOTH_BUDGET_GZIP_BYTES = MAIN_BUDGET_GZIP_BYTES + SIM_BUDGET_GZIP_BYTES;
const DEVICE_BUDGET_GZIP_BYTES = 67_000;

const size = (f) => {
  const raw = readFileSync(new URL(`../dist/${f}`, import.meta.url));
  return { raw: raw.length, gzip: gzipSync(raw, { level: 9 }).length };
};

test(`main module (wasm + glue) gzipped stays within ${MAIN_BUDGET_GZIP_BYTES} bytes`, (t) => {
  const wasm = size('magcal_wasm.wasm');
  const glue = size('magcal_wasm.mjs');
  const main = wasm.gzip + glue.gzip;
  t.diagnostic(`wasm ${wasm.raw} B (gzip ${wasm.gzip} B), glue ${glue.raw} B (gzip ${glue.gzip} B), main module gzip ${main} B`);
  assert.ok(main <= MAIN_BUDGET_GZIP_BYTES, `main module gzip ${main} B exceeds its budget ${MAIN_BUDGET_GZIP_BYTES} B`);
});

test(`simulator module and both modules gzipped stay within ${SIM_BUDGET_GZIP_BYTES} and ${BOTH_BUDGET_GZIP_BYTES} bytes`, (t) => {
  const sim = size('magcal_sim.mjs');
  const both = size('magcal_wasm.wasm').gzip + size('magcal_wasm.mjs').gzip + sim.gzip;
  t.diagnostic(`simulator magcal_sim.mjs ${sim.raw} B (gzip ${sim.gzip} B), both modules gzip ${both} B`);
  assert.ok(sim.gzip <= SIM_BUDGET_GZIP_BYTES, `simulator module gzip ${sim.gzip} B exceeds its budget ${SIM_BUDGET_GZIP_BYTES} B`);
  assert.ok(both <= BOTH_BUDGET_GZIP_BYTES, `both modules gzip ${both} B exceed the budget ${BOTH_BUDGET_GZIP_BYTES} B`);
  // The split is real: the main module carries no simulator bindings.
  assert.ok(!readFileSync(new URL('../dist/magcal_wasm.wasm', import.meta.url)).includes('defaultSimOptions'), 'the simulator is not in the main module');
});

test(`device protocol module gzipped stays within ${DEVICE_BUDGET_GZIP_BYTES} bytes, and the main module has none of it`, (t) => {
  const dev = size('magcal_device.mjs');
  t.diagnostic(`device protocol magcal_device.mjs ${dev.raw} B (gzip ${dev.gzip} B)`);
  assert.ok(dev.gzip <= DEVICE_BUDGET_GZIP_BYTES, `device module gzip ${dev.gzip} B exceeds its budget ${DEVICE_BUDGET_GZIP_BYTES} B`);
  for (const f of ['magcal_wasm.wasm', 'magcal_wasm.mjs'])
    assert.ok(!readFileSync(new URL(`../dist/${f}`, import.meta.url)).includes('checkReadBack'), `the device protocol is not in ${f}`);
});
