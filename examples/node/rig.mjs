#!/usr/bin/env node
// A scripted test rig: open the serial port, capture each azimuth (the rig
// prints its azimuth in a column and turns the carrier), calibrate, verify
// the calibrated roll against the rig's encoder column, write one JSON.
//
//   node examples/node/rig.mjs --port /dev/ttyUSB0 [--baud 115200] --out rig.json \
//        [--azimuth-column azimuth_deg] [--reference encoder] [--record rec.csv] [--idle 2]
//   node examples/node/rig.mjs --replay examples/data/rig-session.csv --out rig.json [--realtime]
//
// --record keeps the bytes the port delivered; --replay feeds such a
// recording through the same path, without hardware. In your own project
// import from 'magcal' and 'magcal/capture' instead of ../../js/src/.
// Needs the `serialport` package for --port (npm install serialport).
import { parseArgs } from 'node:util';
import { createWriteStream, readFileSync, writeFileSync } from 'node:fs';
import { createMagcal, calibrationToJSON } from '../../js/src/index.node.js';
import { CaptureSession, StreamCapture, captureSerialPort, captureFromChunks } from '../../js/src/capture/node.js';

const { values: o } = parseArgs({
  options: {
    port: { type: 'string' }, baud: { type: 'string', default: '115200' }, replay: { type: 'string' },
    realtime: { type: 'boolean' }, out: { type: 'string', default: 'rig-result.json' }, record: { type: 'string' },
    'azimuth-column': { type: 'string', default: 'azimuth_deg' }, reference: { type: 'string', default: 'encoder' },
    idle: { type: 'string', default: '2' }, zero: { type: 'string', default: 'overall' },
  },
});
if (!o.port === !o.replay) {
  console.error('usage: rig.mjs --port PATH | --replay FILE [--out FILE.json] (see the comment at the top)');
  process.exit(2);
}

const m = await createMagcal({ simulator: 'atStart' });
// The rig names the azimuth: the session files every sample under it.
const session = new CaptureSession(m, { azimuthsDeg: [] });
const parser = { azimuth: o['azimuth-column'] };

// The reference column travels with the same bytes: a second parse of the
// stream (same line rules, same dropped partial lines) keeps x, y, azimuth
// and the encoder angle of every sample the session keeps.
class ReferenceLog {
  constructor() {
    this.magcal = m;
    this.sourceFormat = null;
    this.x = [], this.y = [], this.az = [], this.ref = [];
  }
  setSourceFormat(f) { this.sourceFormat = f; }
  addSamples(b) {
    for (let i = 0; i < b.x.length; i++) this.x.push(b.x[i]), this.y.push(b.y[i]), this.az.push(b.azimuthDeg[i]), this.ref.push(b.t[i]);
    return b.x.length;
  }
  flushCoverage() {}
}
const refs = new ReferenceLog();
const refParser = { ...parser, time: o.reference };

const log = (msg) => console.error(`rig: ${msg}`);
session.addEventListener('turn', (e) => log(`azimuth ${e.detail.azimuthDeg}°: ${e.detail.turns} turn(s)`));

let finished;
if (o.replay) {
  // A recording: the bytes as the port delivered them, optionally at 115200 baud.
  const bytes = readFileSync(o.replay);
  const rate = 11520;
  async function* chunks() {
    for (let i = 0; i < bytes.length; i += 1152) {
      yield bytes.subarray(i, i + 1152);
      if (o.realtime) await new Promise((r) => setTimeout(r, (1152 / rate) * 1000));
    }
  }
  const c = captureFromChunks(chunks(), session, { parser });
  const tap = new StreamCapture(refs, { parser: refParser });
  // The same bytes into the reference log.
  for (let i = 0; i < bytes.length; i += 1152) tap.push(bytes.subarray(i, i + 1152));
  tap.finish('end');
  finished = c.done;
  log(`replaying ${o.replay} (${bytes.length} B)`);
} else {
  const record = o.record ? createWriteStream(o.record) : null;
  const link = await captureSerialPort(o.port, { session, baudRate: Number(o.baud), parser });
  let tap = null;
  const attach = (capture) => {
    // A new connection starts mid-line: the tap drops its partial first line too.
    tap = new StreamCapture(refs, { parser: refParser, skipPartialFirstLine: true });
    capture.port.on('data', (chunk) => {
      tap.push(new Uint8Array(chunk.buffer, chunk.byteOffset, chunk.byteLength));
      record?.write(chunk);
    });
    capture.addEventListener('close', () => tap.finish('closed'));
  };
  attach(link.capture);
  link.addEventListener('open', (e) => (log(`port back (connection ${e.detail.connection})`), attach(e.detail.capture)));
  link.addEventListener('disconnect', () => log(`port lost, ${session.totalSamples} samples kept; waiting for it`));
  log(`${o.port} open at ${o.baud} baud; Ctrl-C or ${o.idle} s without data ends the capture`);
  let last = Date.now();
  link.addEventListener('data', () => (last = Date.now()));
  finished = new Promise((resolve) => {
    const timer = setInterval(() => {
      if (session.totalSamples > 0 && Date.now() - last > Number(o.idle) * 1000) done('idle');
    }, 100);
    const done = async (why) => {
      clearInterval(timer);
      await link.stop();
      if (record) await new Promise((r) => record.end(r));
      resolve({ reason: why });
    };
    process.once('SIGINT', () => done('interrupted'));
  });
}

const end = await finished;
session.flushCoverage();
// The placeholder azimuth 0 of a session without a list goes if the rig never printed it.
for (const a of [...session.azimuthsDeg]) if (session.samples(a).x.length === 0 && session.azimuthsDeg.length > 1) session.removeAzimuth(a);
log(`capture ended (${end.reason}): ${session.totalSamples} samples in ${session.azimuthsDeg.length} azimuths`);

const cal = session.calibrate();
const v = m.verify(cal, { x: refs.x, y: refs.y, azimuthDeg: refs.az }, refs.ref, { zero: o.zero });
const { rollDeg, errorDeg, ...verification } = v;
const result = {
  source: o.replay ? { replay: o.replay } : { port: o.port, baudRate: Number(o.baud), record: o.record ?? null },
  samples: session.totalSamples,
  coverage: session.coverage().map((c) => ({ azimuthDeg: c.azimuthDeg, samples: c.samples, turns: c.turns, coveredDeg: c.coveredDeg })),
  calibration: JSON.parse(calibrationToJSON(cal)),
  verification,
};
writeFileSync(o.out, JSON.stringify(result, (k, x) => (typeof x === 'number' && !Number.isFinite(x) ? null : x), 2) + '\n');
const f = (x) => x.toFixed(4);
log(`K = [[${cal.K[0].map(f)}], [${cal.K[1].map(f)}]], b = [${cal.b.map(f)}], quality ${cal.report.quality.grade}`);
log(`roll vs ${o.reference}: mean offset ${f(v.overall.meanDeg)}°, RMS ${f(v.overall.rmsDeg)}°, max ${f(v.overall.maxDeg)}° over ${v.samples} samples`);
const c = v.coefficients;
if (c) log(`deviation A ${f(c.A)} B ${f(c.B)} C ${f(c.C)} D ${f(c.D)} E ${f(c.E)} deg`);
log(`wrote ${o.out}`);
session.close();
