// Writes tests/data/device-protocol.golden: the exact bytes the core's
// encoder (core/src/device, through js/src/device) sends for three
// calibrations (without and with an azimuth offset in version 1, with a roll
// correction in version 2), the replies a receiver must give (and what a
// version-1 receiver answers to version 2), corrupted and
// truncated packets it must refuse, samples with the library's apply()
// results, and the MotionCal packet. test_receiver.c reads it; the JS test
// (js/test/device.test.mjs) checks the encoder still produces it.
// Usage: node examples/firmware/make-golden.mjs [OUT]
import { writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { createMagcal } from '../../js/src/index.node.js';
import { encodeSet, encodeGet, frame, encodeMotionCal, crc32 } from '../../js/src/device/index.js';

const out = process.argv[2] ?? fileURLToPath(new URL('../../tests/data/device-protocol.golden', import.meta.url));
const m = await createMagcal({ simulator: 'atStart' });

/** The golden text (one record per line: TAG SPACE PAYLOAD). */
export async function golden() {
  const lines = ['# magcal device protocol golden file: written by examples/firmware/make-golden.mjs, read by',
    '# examples/firmware/test_receiver.c and js/test/device.test.mjs. TAG payload; tx = bytes sent (plus \\n).'];
  const sim = m.simulate({ seed: 17 });
  const cals = [
    // A calibration without the azimuth offset model (a firmware that does not know its heading).
    { name: 'plain', cal: { ...m.calibrate(sim.sets, { bias: 'mean' }), azimuthOffset: null }, id: undefined },
    { name: 'offset', cal: m.calibrate(sim.sets, { bias: 'harmonic' }), id: 'rig-7.2026_12' },
    // A roll correction (as verify --fit-correction fits one): version 2.
    { name: 'correction', cal: { ...m.calibrate(sim.sets, { bias: 'harmonic' }),
      correction: { order: 3, constantDeg: 0.8125, sinDeg: [0.31, -0.052, 0.0107], cosDeg: [-0.204, 0.0391, 0.00213] } }, id: 'rig-7.v2' },
  ];
  for (const { name, cal, id } of cals) {
    const set = encodeSet(cal, { id });
    const off = cal.azimuthOffset;
    const c = cal.correction;
    const v = set.version;
    lines.push(`case ${name}`);
    lines.push(`values ${[cal.K[0][0], cal.K[0][1], cal.K[1][0], cal.K[1][1], cal.b[0], cal.b[1], off ? 1 : 0,
      off ? off.m[0] : 0, off ? off.m[1] : 0, off ? off.n[0] : 0, off ? off.n[1] : 0,
      ...(c ? [c.order, c.constantDeg, ...c.sinDeg.flatMap((s, k) => [s, c.cosDeg[k]])] : [])].map(String).join(' ')}`);
    lines.push(`tx ${set.line.trimEnd()}`);
    lines.push(`rx ${frame(`MAGCAL,${v},ACK,${set.id},${set.crc}`).trimEnd()}`);
    // A version-1 receiver's answer to this line, and the line the host falls back to.
    if (v === 2) {
      lines.push(`rx1 ${frame('MAGCAL,1,NAK,VERSION').trimEnd()}`);
      lines.push(`fallback ${encodeSet(cal, { id, version: 1 }).line.trimEnd()}`);
    }
    lines.push(`get ${encodeGet().trimEnd()}`);
    lines.push(`readback ${set.id} ${set.crc}`);
    // Samples through the library's apply(), with and without the heading.
    for (const [k, i] of [[0, 0], [0, 90], [3, 45], [5, 200], [7, 359]]) {
      const s = sim.sets[k];
      const x = s.x[i], y = s.y[i], psi = s.azimuthDeg;
      const a = m.apply(cal, [x], [y]);
      lines.push(`apply ${x} ${y} - ${a.x[0]} ${a.y[0]}`);
      // The corrected roll the library gives for the calibrated roll (the receiver's corrected_roll must match).
      if (c) lines.push(`roll ${m.apply({ ...cal, correction: null }, [x], [y]).rollDeg[0]} ${a.rollDeg[0]}`);
      if (off) {
        const h = m.apply(cal, [x], [y], { headingDeg: psi });
        lines.push(`apply ${x} ${y} ${psi} ${h.x[0]} ${h.y[0]}`);
      }
    }
    // What must be refused, and with which NAK code.
    const t = set.line.trimEnd();
    const flip = (s, at) => s.slice(0, at) + String.fromCharCode(s.charCodeAt(at) ^ 0x01) + s.slice(at + 1);
    lines.push(`bad CRC ${flip(t, 30)}`);
    lines.push(`bad CRC ${t.slice(0, -8)}${((crc32(t.slice(1, -9)) ^ 1) >>> 0).toString(16).toUpperCase().padStart(8, '0')}`);
    lines.push(`bad FORMAT ${t.slice(0, t.length - 20)}`);
    lines.push(`bad FORMAT ${t.slice(0, -3)}`);
    lines.push(`bad FORMAT ${frame(t.slice(1, t.lastIndexOf('*')).replace(/,([^,]*)$/, ',$1,0')).trimEnd()}`);
    lines.push(`bad FORMAT ${frame(t.slice(1, t.lastIndexOf('*')).replace(/,SET,[^,]*,/, ',SET,bad id!,')).trimEnd()}`);
    lines.push(`bad VALUE ${frame(t.slice(1, t.lastIndexOf('*')).replace(/,SET,([^,]*),[^,]*,/, ',SET,$1,1e999,')).trimEnd()}`);
    lines.push(`bad VERSION ${frame(t.slice(1, t.lastIndexOf('*')).replace(/^MAGCAL,\d,/, 'MAGCAL,3,')).trimEnd()}`);
    if (v === 2) {
      const body = t.slice(1, t.lastIndexOf('*'));
      lines.push(`bad FORMAT ${frame(body.replace(/,3,([^,]*),/, ',4,$1,')).trimEnd()}`); // order 4 with order 3's terms
      lines.push(`bad FORMAT ${frame(body.replace(/,3,([^,]*),/, ',9,$1,')).trimEnd()}`); // beyond the order limit
      lines.push(`bad VALUE ${frame(body.replace(/,3,0\.8125,/, ',3,180.5,')).trimEnd()}`); // a term beyond +-180 deg
      lines.push(`bad VALUE ${frame(body.replace(/,3,0\.8125,0\.31,/, ',3,0.8125,40,')).trimEnd()}`); // slope beyond 0.5
    }
    lines.push(`bad LENGTH ${t.slice(0, -9)}${'0'.repeat(820)}${t.slice(-9)}`);
    // Cut short and followed at once by a whole packet: the cut one is dropped, the next one stored.
    lines.push(`cut ${t.slice(0, 57)}`);
    if (!off && !c) lines.push(`motioncal ${cal.report.outputRadius} ${Buffer.from(encodeMotionCal(cal).bytes).toString('hex')}`);
  }
  lines.push(`bad EMPTY-GET ${encodeGet().trimEnd()}`);
  return `${lines.join('\n')}\n`;
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  writeFileSync(out, await golden());
  console.log(`wrote ${out}`);
}
