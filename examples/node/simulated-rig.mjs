#!/usr/bin/env node
// A simulated rig on a serial line, to try rig.mjs and `magcal capture`
// without hardware: prints "azimuth_deg,x,y,encoder" lines of the seeded
// simulator (8 azimuths, one turn each) to a tty at a baud rate's pace.
//
//   socat -d -d pty,raw,echo=0,link=/tmp/rig-dev pty,raw,echo=0,link=/tmp/rig-port &
//   node examples/node/rig.mjs --port /tmp/rig-port --record rec.csv &
//   node examples/node/simulated-rig.mjs /tmp/rig-dev [--seed 61] [--baud 115200]
//
// The encoder reads the true roll plus a mounting offset (--encoder-offset,
// default 12.5 degrees) at 0.01 degree resolution, counting on across turns.
import { parseArgs } from 'node:util';
import { open } from 'node:fs/promises';
import { constants } from 'node:fs';
import { createMagcal } from '../../js/src/index.node.js';

const { values: o, positionals } = parseArgs({
  allowPositionals: true,
  options: { seed: { type: 'string', default: '61' }, baud: { type: 'string', default: '115200' }, 'encoder-offset': { type: 'string', default: '12.5' } },
});
if (positionals.length !== 1) {
  console.error('usage: simulated-rig.mjs DEVICE [--seed N] [--baud N] [--encoder-offset DEG]');
  process.exit(2);
}
const m = await createMagcal({ simulator: 'atStart' });
const sim = m.simulate({ seed: Number(o.seed) });
const lines = ['azimuth_deg,x,y,encoder'];
let turns = 0, prev = NaN;
for (const s of sim.sets) {
  for (let i = 0; i < s.x.length; i++) {
    // An incremental encoder counts on: unwrap the true roll.
    const r = s.trueRollDeg[i];
    if (Number.isFinite(prev) && r - prev < -180) turns++;
    if (Number.isFinite(prev) && r - prev > 180) turns--;
    prev = r;
    lines.push(`${s.azimuthDeg},${s.x[i]},${s.y[i]},${(r + 360 * turns + Number(o['encoder-offset'])).toFixed(2)}`);
  }
}
const bytes = new TextEncoder().encode(lines.join('\n') + '\n');
// 8N1: 10 bits a byte.
const rate = Number(o.baud) / 10;
const fh = await open(positionals[0], constants.O_WRONLY | constants.O_NOCTTY);
const t0 = performance.now();
let sent = 0;
while (sent < bytes.length) {
  const due = Math.min(bytes.length, Math.floor(((performance.now() - t0) / 1000) * rate));
  if (due > sent) {
    await fh.write(bytes.subarray(sent, due));
    sent = due;
  }
  await new Promise((r) => setTimeout(r, 10));
}
await fh.close();
console.error(`simulated-rig: ${bytes.length} B (${lines.length - 1} samples) in ${((performance.now() - t0) / 1000).toFixed(2)} s`);
