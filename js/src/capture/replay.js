/**
 * Replays recorded samples into a session in real time (at their recorded
 * timestamps or at a given rate), as a device would deliver them: for test
 * rigs, demos and measuring whether live refit keeps up.
 * @module magcal/capture/replay
 */
import { MagcalError } from '../errors.js';

const clock = () => performance.now();
const sleep = (/** @type {number} */ ms) => new Promise((r) => setTimeout(r, ms));

/**
 * Parses a whole CSV text with the core's parser.
 * @param {import('../../index.d.ts').Magcal} magcal
 * @param {string | Uint8Array} text
 * @param {import('../../index.d.ts').StreamParserOptions} [parserOptions]
 */
export function parseRecording(magcal, text, parserOptions) {
  const p = magcal.createStreamParser(parserOptions);
  const a = p.feed(text);
  const b = p.finish();
  /** @param {'x' | 'y' | 't' | 'azimuthDeg'} k */
  const join = (k) => {
    const out = new Float64Array(a.count + b.count);
    out.set(a[k]);
    out.set(b[k], a.count);
    return out;
  };
  return { x: join('x'), y: join('y'), t: join('t'), azimuthDeg: join('azimuthDeg'), hasTime: p.hasTime, rejected: p.rejectedCount };
}

/**
 * Feeds samples into `session.addSamples` on schedule. With `rateHz` sample
 * i is due at i / rateHz seconds; without it at t[i] - t[0] (the recorded
 * rate; needs timestamps). `speed` multiplies the rate. Samples keep their
 * recorded timestamps. Resolves to what was delivered and how late.
 * @param {{x: Float64Array, y: Float64Array, t?: Float64Array, azimuthDeg?: Float64Array}} samples
 * @param {any} session CaptureSession
 * @param {{rateHz?: number, speed?: number, signal?: AbortSignal}} [options]
 */
export async function replaySamples(samples, session, options = {}) {
  const n = samples.x.length;
  const speed = options.speed ?? 1;
  if (!(speed > 0)) throw new MagcalError('INVALID_ARGUMENT', `speed must be > 0, got ${speed}`);
  const t = samples.t;
  /** @type {(i: number) => number} due time of sample i, seconds from the start */
  let due;
  if (options.rateHz !== undefined) {
    if (!(options.rateHz > 0)) throw new MagcalError('INVALID_ARGUMENT', `rateHz must be > 0, got ${options.rateHz}`);
    const r = options.rateHz;
    due = (i) => i / r / speed;
  } else {
    if (!t || n === 0 || !t.every(Number.isFinite))
      throw new MagcalError('INVALID_ARGUMENT', 'the recording has no (complete) time column: give options.rateHz to replay it');
    const t0 = t[0];
    due = (i) => (t[i] - t0) / speed;
  }
  const start = clock();
  let i = 0;
  let batches = 0;
  let maxLateMs = 0;
  while (i < n) {
    if (options.signal?.aborted) break;
    const elapsed = (clock() - start) / 1000;
    let j = i;
    while (j < n && due(j) <= elapsed) j++;
    if (j > i) {
      maxLateMs = Math.max(maxLateMs, (elapsed - due(i)) * 1000);
      session.addSamples({
        x: samples.x.subarray(i, j), y: samples.y.subarray(i, j),
        t: t ? t.subarray(i, j) : undefined, azimuthDeg: samples.azimuthDeg ? samples.azimuthDeg.subarray(i, j) : undefined,
      });
      batches++;
      i = j;
    }
    if (i < n) await sleep(Math.max(0, Math.min(50, (due(i) - (clock() - start) / 1000) * 1000)));
  }
  session.flushCoverage();
  const seconds = (clock() - start) / 1000;
  return { samples: i, batches, seconds, samplesPerSecond: i / seconds, maxLateMs };
}

/**
 * Parses a recorded CSV (text or bytes) and replays it.
 * @param {string | Uint8Array} text
 * @param {any} session CaptureSession
 * @param {{rateHz?: number, speed?: number, signal?: AbortSignal, parser?: import('../../index.d.ts').StreamParserOptions}} [options]
 */
export async function replayCsv(text, session, options = {}) {
  const rec = parseRecording(session.magcal, text, options.parser);
  const r = await replaySamples({ ...rec, t: rec.hasTime ? rec.t : undefined }, session, options);
  return { ...r, rejected: rec.rejected };
}
