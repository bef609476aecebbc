// magcal/device: the line protocol's bytes (against the golden file the C
// receiver is tested on), the exchange with a device (ACK, NAK, timeout,
// read-back), MotionCal's packet and the C header export.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, mkdtempSync, writeFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { execFileSync } from 'node:child_process';
import {
  crc32, crc16, encodeSet, encodeGet, parseLine, frame, calibrationId, checkReadBack, encodeMotionCal, decodeMotionCal,
  sendCalibration, LineQueue, calibrationHeaderFile, NAK_CODES, fallbackAfterNak,
} from '../src/device/index.js';

const hasCc = () => { try { execFileSync('cc', ['--version'], { stdio: 'ignore' }); return true; } catch { return false; } };
const golden = readFileSync(new URL('../../tests/data/device-protocol.golden', import.meta.url), 'utf8').split('\n');
/** The golden file's cases: the calibration's numbers, the SET line, the expected ACK. */
function cases() {
  const out = [];
  let c = null;
  for (const l of golden) {
    const [tag, ...rest] = l.split(' ');
    const p = rest.join(' ');
    if (tag === 'case') out.push((c = { name: p }));
    else if (tag === 'values') c.v = p.split(' ').map(Number);
    else if (tag === 'tx') c.tx = p;
    else if (tag === 'rx') c.rx = p;
    else if (tag === 'get') c.get = p;
    else if (tag === 'motioncal') c.motioncal = p;
    else if (tag === 'fallback') c.fallback = p;
  }
  return out;
}
/** The golden values: the 11 numbers, then (version 2) order, C0, s1, c1, ... */
const calOf = (v) => ({ K: [[v[0], v[1]], [v[2], v[3]]], b: [v[4], v[5]], azimuthOffset: v[6] ? { m: [v[7], v[8]], n: [v[9], v[10]] } : null,
  correction: v.length > 11 && v[11] > 0 ? { order: v[11], constantDeg: v[12], sinDeg: v.slice(13).filter((_, i) => i % 2 === 0), cosDeg: v.slice(13).filter((_, i) => i % 2 === 1) } : null });

test('CRC-32 and CRC-16 check values', () => {
  assert.equal(crc32('123456789'), 0xcbf43926);
  assert.equal(crc16(new TextEncoder().encode('123456789')), 0x4b37); // CRC-16/MODBUS
});

test('the encoder produces the golden bytes the C receiver is tested on', () => {
  const cs = cases();
  assert.deepEqual(cs.map((c) => c.name), ['plain', 'offset', 'correction']);
  for (const c of cs) {
    const id = c.tx.split(',')[3];
    const set = encodeSet(calOf(c.v), { id: c.name === 'plain' ? undefined : id });
    assert.equal(set.line, `${c.tx}\n`, `${c.name}: SET line`);
    assert.equal(set.version, c.name === 'correction' ? 2 : 1, `${c.name}: version 2 only with a correction`);
    assert.equal(Buffer.from(set.bytes).toString(), `${c.tx}\n`);
    assert.equal(frame(`MAGCAL,${set.version},ACK,${set.id},${set.crc}`), `${c.rx}\n`, `${c.name}: ACK`);
    if (c.fallback) assert.equal(encodeSet(calOf(c.v), { id, version: 1 }).line, `${c.fallback}\n`, 'the version-1 fallback line');
    assert.equal(encodeGet(), `${c.get}\n`);
    if (c.name === 'plain') assert.equal(set.id, calibrationId(calOf(c.v)), 'default id = CRC-32 of the numbers');
    if (c.motioncal) {
      const [field, hex] = c.motioncal.split(' ');
      assert.equal(Buffer.from(encodeMotionCal(calOf(c.v), { fieldStrength: Number(field) }).bytes).toString('hex'), hex);
    }
  }
});

test('bad calibrations and ids are refused with a message naming the value', () => {
  const ok = calOf([1, 0, 0, 1, 2, 3, 0, 0, 0, 0, 0]);
  assert.throws(() => encodeSet({ ...ok, K: [[1, NaN], [0, 1]] }), /K\[0\]\[1\] must be a finite number, got NaN/);
  assert.throws(() => encodeSet({ ...ok, K: [[1, 2], [2, 4]] }), /singular/);
  assert.throws(() => encodeSet(ok, { id: 'has space' }), /calibration id must be 1 to 32/);
  assert.throws(() => encodeSet(ok, { id: 'x'.repeat(33) }), /calibration id/);
  assert.throws(() => encodeMotionCal({ ...ok, azimuthOffset: { m: [1, 0], n: [0, 1] } }), /no field for the azimuth offset/);
});

test('parseLine: checksum, version and non-magcal lines', () => {
  const l = frame('MAGCAL,1,ACK,abc,0000ABCD');
  assert.deepEqual(parseLine(l), { ok: true, version: 1, verb: 'ACK', fields: ['abc', '0000ABCD'] });
  assert.deepEqual(parseLine(frame('MAGCAL,2,ACK,abc,0000ABCD')), { ok: true, version: 2, verb: 'ACK', fields: ['abc', '0000ABCD'] });
  assert.equal(parseLine('12.5,100,200').error, 'not a magcal message');
  assert.match(parseLine(l.replace('abc', 'abd')).error, /checksum mismatch/);
  assert.match(parseLine(frame('MAGCAL,3,ACK')).error, /protocol version 3, expected 1 or 2/);
  assert.match(parseLine('$MAGCAL,1,ACK').error, /no \*CRC/);
});

test('MotionCal: a non-symmetric K is sent as its symmetric factor, the rotation reported', () => {
  const th = (3 * Math.PI) / 180;
  const S = [[1.2, 0.1], [0.1, 0.9]];
  const R = [[Math.cos(th), -Math.sin(th)], [Math.sin(th), Math.cos(th)]];
  const K = [[R[0][0] * S[0][0] + R[0][1] * S[1][0], R[0][0] * S[0][1] + R[0][1] * S[1][1]], [R[1][0] * S[0][0] + R[1][1] * S[1][0], R[1][0] * S[0][1] + R[1][1] * S[1][1]]];
  const mc = encodeMotionCal({ K, b: [10.5, -3.25], report: { outputRadius: 48 } });
  assert.ok(Math.abs(mc.droppedRotationDeg - 3) < 1e-12, String(mc.droppedRotationDeg));
  const d = decodeMotionCal(mc.bytes);
  assert.ok(d.ok);
  assert.deepEqual(d.hardIron, [10.5, -3.25, 0]);
  assert.equal(d.field, 48);
  for (const [i, j] of [[0, 0], [0, 1], [1, 1]]) assert.ok(Math.abs(d.softIron[i][j] - S[i][j]) < 1e-7, `S[${i}][${j}]`);
  assert.equal(d.softIron[2][2], 1);
  const bad = mc.bytes.slice();
  bad[30] ^= 1;
  assert.equal(decodeMotionCal(bad).ok, false);
});

/** An in-process device: the receiver's rules (examples/firmware) over a LineQueue link. */
function device({ corrupt = false, silent = false, storeAsFloat = false, wrongId = false, v1Only = false } = {}) {
  const lines = new LineQueue();
  const written = [];
  let stored = null;
  let n = 0;
  const link = {
    lines,
    async write(bytes) {
      written.push(...bytes);
      let text = Buffer.from(bytes).toString();
      if (corrupt && n++ === 0) text = text.slice(0, 30) + String.fromCharCode(text.charCodeAt(30) ^ 4) + text.slice(31);
      if (silent) return;
      const p = parseLine(text);
      if (!p.ok) return setTimeout(() => lines.push(frame('MAGCAL,1,NAK,CRC')), 5);
      if (v1Only && p.version !== 1) return setTimeout(() => lines.push(frame('MAGCAL,1,NAK,VERSION')), 5);
      if (p.verb === 'SET') {
        const crc = text.trimEnd().slice(-8);
        stored = { version: p.version, id: wrongId ? 'other' : p.fields[0], crc, v: p.fields.slice(1).map((s) => (storeAsFloat ? Math.fround(Number(s)) : Number(s))) };
        // Sample lines from the sensor interleave with the answer.
        setTimeout(() => lines.push(`12.5,100,200\n${frame(`MAGCAL,${p.version},ACK,${p.fields[0]},${crc}`)}`), 5);
      } else if (p.verb === 'GET') setTimeout(() => lines.push(frame(`MAGCAL,${stored.version},CAL,${stored.id},${stored.crc},${stored.v.join(',')}`)), 5);
    },
  };
  return { link, written };
}

test('sendCalibration: ACK and read-back; NAK, timeout and a wrong read-back are reported', async () => {
  const cal = calOf(cases()[1].v);
  const d = device();
  const r = await sendCalibration(d.link, cal, { id: 'board-1' });
  assert.equal(r.ok, true, r.message);
  assert.equal(r.stage, 'readback');
  assert.equal(Buffer.from(d.written).toString(), encodeSet(cal, { id: 'board-1' }).line + encodeGet());
  // A float device: within float precision is equal.
  assert.equal((await sendCalibration(device({ storeAsFloat: true }).link, cal)).ok, true);
  const nak = await sendCalibration(device({ corrupt: true }).link, cal);
  assert.deepEqual([nak.ok, nak.code, nak.stage], [false, 'CRC', 'ack']);
  assert.ok(nak.message.endsWith(`NAK CRC, ${NAK_CODES.CRC}; nothing was stored`), nak.message);
  const t = await sendCalibration(device({ silent: true }).link, cal, { timeoutMs: 50 });
  assert.deepEqual([t.ok, t.code], [false, 'TIMEOUT']);
  const w = await sendCalibration(device({ wrongId: true }).link, cal);
  assert.deepEqual([w.ok, w.code, w.stage], [false, 'MISMATCH', 'readback']);
  assert.match(w.message, /id other, sent /);
});

test('version 2: the correction is sent and read back; a version-1 device gets it in version 1, the correction left on the host', async () => {
  const c = cases()[2];
  const cal = calOf(c.v);
  const d = device();
  const r = await sendCalibration(d.link, cal, { id: 'rig-7.v2' });
  assert.equal(r.ok, true, r.message);
  assert.equal(r.version, 2);
  assert.equal(r.readBack.values.length, 11 + 2 + 2 * cal.correction.order);
  assert.equal(r.fallback, undefined);
  assert.equal(Buffer.from(d.written).toString(), `${c.tx}\n${encodeGet()}`);
  const old = device({ v1Only: true });
  const f = await sendCalibration(old.link, cal, { id: 'rig-7.v2' });
  assert.equal(f.ok, true, f.message);
  assert.deepEqual([f.version, f.fallback.from, f.fallback.code], [1, 2, 'VERSION']);
  assert.match(f.message, /speaks protocol version 1 only \(NAK VERSION to version 2\).*roll correction \(order 3\).*stays on the host/);
  assert.equal(Buffer.from(old.written).toString(), `${c.tx}\n${c.fallback}\n${encodeGet()}`);
  // Known to speak version 1: straight to version 1, no refusal needed.
  const known = device({ v1Only: true });
  const k = await sendCalibration(known.link, cal, { id: 'rig-7.v2', deviceVersion: 1 });
  assert.deepEqual([k.ok, k.version, Buffer.from(known.written).toString()], [true, 1, `${c.fallback}\n${encodeGet()}`]);
  // The core's rule: only a refusal that means "version 1 here", only to a device not known to speak 2.
  assert.equal(fallbackAfterNak(2, 0, 'VERSION', 3).retryV1, true);
  assert.equal(fallbackAfterNak(2, 0, 'FORMAT', 3).retryV1, true);
  assert.equal(fallbackAfterNak(2, 0, 'CRC', 3).retryV1, false);
  assert.equal(fallbackAfterNak(2, 2, 'FORMAT', 3).retryV1, false);
  assert.equal(fallbackAfterNak(1, 0, 'VERSION', 0).retryV1, false);
  // The correction's limits are the core's.
  assert.throws(() => encodeSet({ ...cal, correction: { ...cal.correction, constantDeg: 200 } }), /correction.constant_deg = 200 deg is beyond \+-180/);
  assert.throws(() => encodeSet({ ...cal, correction: { order: 9, constantDeg: 0, sinDeg: Array(9).fill(0), cosDeg: Array(9).fill(0) } }), /correction.order = 9 is outside \[0, 8\]/);
});

test('checkReadBack: a value off by more than float precision is named', () => {
  const cal = calOf([1.5, 0.01, 0.01, 0.75, 120.5, -33.25, 0, 0, 0, 0, 0]);
  const set = encodeSet(cal);
  const f = [set.id, set.crc, 1.5, 0.01, 0.01, 0.75, 120.5 * (1 + 1e-6), -33.25, 0, 0, 0, 0, 0].map(String);
  const r = checkReadBack({ verb: 'CAL', fields: f }, set);
  assert.equal(r.ok, false);
  assert.deepEqual(r.problems, [`b0 read back ${f[6]}, sent 120.5`]);
});

test('C header: include guard, azimuth offset, provenance; values read back exactly', () => {
  const v = cases()[1].v;
  const cal = { ...calOf(v), options: { method: 'joint', fit: 'geometric' }, report: { quality: { grade: 'A' }, outputRadius: 47.25 } };
  const h = calibrationHeaderFile(cal, { id: 'rig-7', date: '2026-12-16T18:00:00Z' });
  assert.match(h, /^#ifndef MAGCAL_CALIBRATION_H\n#define MAGCAL_CALIBRATION_H\n/);
  assert.match(h, /#endif \/\* MAGCAL_CALIBRATION_H \*\/\n$/);
  assert.match(h, /#define MAGCAL_CALIBRATION_ID "rig-7"/);
  assert.match(h, /#define MAGCAL_CALIBRATION_DATE "2026-12-16T18:00:00Z"/);
  assert.match(h, /#define MAGCAL_CALIBRATION_METHOD "joint \/ geometric fit"/);
  assert.match(h, /#define MAGCAL_CALIBRATION_GRADE "A"/);
  assert.match(h, /#define MAGCAL_HAS_AZIMUTH_OFFSET 1/);
  const arr = (name) => h.match(new RegExp(`${name}\\[2\\] = \\{([^}]*)\\}`))[1].split(',').map(Number);
  assert.deepEqual(arr('MAGCAL_M'), [v[7], v[8]]);
  assert.deepEqual(arr('MAGCAL_N'), [v[9], v[10]]);
  assert.deepEqual(arr('MAGCAL_B'), [v[4], v[5]]);
  assert.ok(h.includes('MAGCAL_EXPECTED_RADIUS = 47.25;'));
  assert.match(calibrationHeaderFile({ ...calOf(cases()[0].v) }, { prefix: 'IMU' }), /#define IMU_HAS_AZIMUTH_OFFSET 0\nstatic const double IMU_M\[2\] = \{0\.0, 0\.0\};/);
  assert.throws(() => calibrationHeaderFile(cal, { prefix: '1x' }), /C identifier/);
});

test('C header: the correction compiled in C gives the core\'s corrected roll', { skip: !hasCc() && 'no cc' }, async () => {
  const { createMagcal } = await import('../src/index.node.js');
  const m = await createMagcal();
  const cal = calOf(cases()[2].v);
  const dir = mkdtempSync(join(tmpdir(), 'magcal-header-'));
  writeFileSync(join(dir, 'cal.h'), calibrationHeaderFile(cal, { id: 'rig-7.v2', date: '2026-12-25T00:00:00Z' }));
  // The firmware's loop: the calibrated roll, then the header's correction.
  writeFileSync(join(dir, 'roll.c'), `#include <math.h>
#include <stdio.h>
#include "cal.h"
int main(void) {
  double r;
  while (scanf("%lf", &r) == 1) {
    double t = r * 3.14159265358979323846 / 180.0, c = MAGCAL_CORRECTION_C0, out;
    int k;
    for (k = 1; k <= MAGCAL_CORRECTION_ORDER; k++) c += MAGCAL_CORRECTION_SIN[k - 1] * sin(k * t) + MAGCAL_CORRECTION_COS[k - 1] * cos(k * t);
    out = fmod(r - c, 360.0);
    if (out <= -180.0) out += 360.0;
    if (out > 180.0) out -= 360.0;
    printf("%.17g\\n", out);
  }
  return 0;
}
`);
  execFileSync('cc', ['-std=c99', '-Wall', '-Werror', '-o', join(dir, 'roll'), join(dir, 'roll.c'), '-lm']);
  const xs = [], ys = [];
  for (let i = 0; i < 72; i++) {
    const a = (i * 5 + 0.3) * Math.PI / 180;
    xs.push(1500 + 900 * Math.cos(a)), ys.push(-900 + 820 * Math.sin(a));
  }
  const raw = m.apply({ ...cal, correction: null }, xs, ys).rollDeg;
  const want = m.apply(cal, xs, ys).rollDeg;
  const got = execFileSync(join(dir, 'roll'), { input: Array.from(raw, String).join('\n') }).toString().trim().split('\n').map(Number);
  assert.equal(got.length, 72);
  let worst = 0;
  got.forEach((g, i) => { worst = Math.max(worst, Math.abs(((g - want[i] + 540) % 360) - 180)); });
  assert.ok(worst <= 1e-9, `worst difference ${worst} deg`);
  assert.ok(Math.max(...Array.from(raw, (r, i) => Math.abs(((r - want[i] + 540) % 360) - 180))) > 0.3, 'the correction changes the roll');
  const plain = calibrationHeaderFile(calOf(cases()[0].v));
  assert.match(plain, /#define MAGCAL_CORRECTION_ORDER 0\nstatic const double MAGCAL_CORRECTION_C0 = 0\.0;/);
  rmSync(dir, { recursive: true });
});
