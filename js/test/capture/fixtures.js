// Shared by the capture tests: one wasm instance, a seeded 8-azimuth
// capture, and the CSV text a device would print for it.
import { createMagcal } from '../../src/index.node.js';

export const m = await createMagcal({ simulator: 'atStart' });
export const sim = m.simulate({ seed: 11 });

/** A device's output: header, then "t,x,y" lines; azimuth k starts at t = 10 k s. */
export function deviceText(sets = sim.sets, { header = true, garbageEvery = 0 } = {}) {
  const lines = header ? ['t,x,y'] : [];
  sets.forEach((s, k) => {
    for (let i = 0; i < s.x.length; i++) {
      lines.push(`${10 * k + s.t[i]},${s.x[i]},${s.y[i]}`);
      if (garbageEvery && i % garbageEvery === 0) lines.push(i % 2 ? 'ERR sensor timeout' : '#comment');
    }
  });
  return lines.join('\n') + '\n';
}

/** Irregular chunking (sizes 1..97 bytes, deterministic). */
export function chunksOf(bytes, seed = 1) {
  const out = [];
  let s = seed;
  for (let i = 0; i < bytes.length;) {
    s = (s * 1103515245 + 12345) % 2147483648;
    const n = 1 + (s % 97);
    out.push(bytes.subarray(i, i + n));
    i += n;
  }
  return out;
}

/** Feeds every simulated set into a session in batches of 7, switching azimuth like a person. */
export function fill(session, sets = sim.sets) {
  for (const s of sets) {
    session.setAzimuth(s.azimuthDeg);
    for (let i = 0; i < s.x.length; i += 7)
      session.addSamples({ x: s.x.subarray(i, i + 7), y: s.y.subarray(i, i + 7), t: s.t.subarray(i, i + 7) });
  }
  session.flushCoverage();
  return session;
}

export const bitsEqual = (a, b) =>
  a.length === b.length && Buffer.compare(Buffer.from(a.buffer, a.byteOffset, a.byteLength), Buffer.from(b.buffer, b.byteOffset, b.byteLength)) === 0;
