// The wasm heap is capped (-sMAXIMUM_MEMORY, 1 GB): input bigger than the
// cap must fail with a MagcalError, never crash the process, and leave a way
// back (createMagcal() loads a fresh instance). Its own file: it breaks the
// instance it uses, and node --test runs each file in its own process.
import test from 'node:test';
import assert from 'node:assert/strict';
import { MAX_SAMPLES_PER_CALL, MagcalError, createMagcal } from '../src/index.node.js';

const GiB = 1024 * 1024 * 1024;

test('a calibration past the per-call cap is LIMIT_EXCEEDED before it reaches the heap', async () => {
  const m = await createMagcal();
  const n = MAX_SAMPLES_PER_CALL + 1;
  assert.throws(() => m.calibrate({ xy: new Float64Array(2 * n), counts: [n], azimuthsDeg: [0] }),
    (e) => e instanceof MagcalError && e.code === 'LIMIT_EXCEEDED');
  assert.equal(m.aborted, false);
});

test('a parser chunk larger than the whole wasm heap never crashes: sliced, or a MagcalError and a new instance works', async () => {
  const m = await createMagcal();
  const p = m.createStreamParser();
  let err;
  try {
    p.feed(new Uint8Array(GiB + 1));
  } catch (e) {
    err = e;
  }
  if (!err) {
    // Fed in slices (js/src/parser.js): one line past the length cap,
    // rejected when its newline comes.
    p.feed('\n');
    assert.equal(p.rejected[0].code, 'LINE_TOO_LONG');
    assert.equal(m.aborted, false);
    return;
  }
  assert.ok(err instanceof MagcalError, `expected a MagcalError, got ${err}`);
  assert.ok(['OUT_OF_MEMORY', 'LIMIT_EXCEEDED', 'INTERNAL'].includes(err.code), err.code);
  if (m.aborted) {
    // The trapped module refuses further calls with a clear error ...
    assert.throws(() => m.fitEllipse([1, 0, 0, 1, -1, 0, 0, -1, 0.7, 0.7]), (e) => e instanceof MagcalError && /createMagcal/.test(e.message));
    // ... and createMagcal() hands out a fresh, working one.
    const fresh = await createMagcal();
    assert.notEqual(fresh, m);
    assert.equal(fresh.aborted, false);
    const f = fresh.fitEllipse({ x: [1, 0, -1, 0, 0.6, -0.6], y: [0, 1, 0, -1, 0.8, -0.8] }, { method: 'lsq' });
    assert.ok(Math.abs(f.centre[0]) < 1e-9 && Math.abs(f.semiMajor - 1) < 1e-9);
  }
});

test('a chunk larger than the heap cap is fed in slices, or fails with OUT_OF_MEMORY or LIMIT_EXCEEDED', async () => {
  const m = await createMagcal();
  const p = m.createStreamParser();
  let err;
  try {
    // 1 GiB + 1 of NUL bytes: one line, far past the line-length cap.
    p.feed(new Uint8Array(GiB + 1));
    p.feed('\n1,2\n');
  } catch (e) {
    err = e;
  }
  if (err) {
    assert.ok(err instanceof MagcalError);
    assert.ok(['OUT_OF_MEMORY', 'LIMIT_EXCEEDED'].includes(err.code), err.code);
  } else {
    assert.equal(p.rejectedCount, 1);
    assert.equal(p.rejected[0].code, 'LINE_TOO_LONG');
    assert.equal(p.samples, 1);
  }
});
