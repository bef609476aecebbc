// Parses a whole recorded file with a fresh parser of its own (its own
// header, delimiter and columns: nothing carries over from an earlier
// import or from the serial port). Runs in the import worker, or on the
// main thread when workers are not available; the same code either way.

const CHUNK = 1 << 20; // bytes read and parsed per step (a few ms of work)

/** Growable Float64Array columns. */
class Columns {
  constructor(names) {
    this.names = names;
    this.n = 0;
    this.cap = 0;
    for (const k of names) this[k] = new Float64Array(0);
  }
  add(batch, count = batch.count) {
    if (this.n + count > this.cap) {
      this.cap = Math.max(this.n + count, this.cap * 2, 4096);
      for (const k of this.names) {
        const a = new Float64Array(this.cap);
        a.set(this[k].subarray(0, this.n));
        this[k] = a;
      }
    }
    // A batch without labels (numbers in the azimuth column) is label -1.
    for (const k of this.names) if (batch[k]) this[k].set(batch[k].subarray(0, count), this.n); else this[k].fill(-1, this.n, this.n + count);
    this.n += count;
  }
  trimmed() {
    return Object.fromEntries(this.names.map((k) => [k, this[k].slice(0, this.n)]));
  }
}

const countNewlines = (bytes) => {
  let n = 0;
  for (let i = 0; i < bytes.length; i++) if (bytes[i] === 10) n++;
  return n;
};

/**
 * @param {any} magcal createMagcal()'s API
 * @param {Blob} file
 * @param {{parser: object, maxSamples: number}} opts parser options (explicit columns) and the sample budget
 * @param {{progress?: (done: number, total: number, samples: number) => void, cancelled?: () => boolean, yieldEvery?: () => Promise<void>}} hooks
 * @returns {Promise<{cancelled: boolean, samples: number, columns: any, rejected: any[], rejectedCount: number, lines: number,
 *   header: string[], hasAzimuth: boolean, hasTime: boolean, capMessage: string, linesNotRead: number, error: string}>}
 */
export async function parseFile(magcal, file, opts, hooks = {}) {
  const parser = magcal.createStreamParser({ ...opts.parser, maxSamples: Math.max(0, opts.maxSamples) });
  const cols = new Columns(['x', 'y', 'azimuthDeg', 't', 'line', 'label']);
  let capMessage = '';
  let linesNotRead = 0;
  let newlines = 0;
  let lastByte = 10;
  let error = '';
  let cancelled = false;
  let info = null;
  try {
    for (let at = 0; at < file.size; at += CHUNK) {
      if (hooks.cancelled?.()) {
        cancelled = true;
        break;
      }
      const bytes = new Uint8Array(await file.slice(at, at + CHUNK).arrayBuffer());
      newlines += countNewlines(bytes);
      lastByte = bytes.length ? bytes[bytes.length - 1] : lastByte;
      if (!capMessage) {
        try {
          cols.add(parser.feed(bytes));
        } catch (e) {
          if (e?.code !== 'LIMIT_EXCEEDED') throw e;
          // The parser's own message ("line N: more than M samples ..."); the
          // rest of the file is only counted, so the report can say how much.
          capMessage = e.message;
          if (e.details?.samples) cols.add(e.details.samples);
        }
      }
      hooks.progress?.(Math.min(file.size, at + CHUNK), file.size, cols.n);
      await hooks.yieldEvery?.();
    }
    if (!cancelled && !capMessage) {
      try {
        cols.add(parser.finish());
      } catch (e) {
        if (e?.code !== 'LIMIT_EXCEEDED') throw e;
        capMessage = e.message;
        if (e.details?.samples) cols.add(e.details.samples);
      }
    }
    if (capMessage && !cancelled) {
      const total = newlines + (lastByte !== 10 && file.size > 0 ? 1 : 0);
      linesNotRead = Math.max(0, total - (cols.n ? cols.line[cols.n - 1] : 0));
    }
  } catch (e) {
    error = e?.message ?? String(e);
  } finally {
    info = {
      rejected: parser.rejected, rejectedCount: parser.rejectedCount, lines: parser.lines,
      header: parser.header, hasAzimuth: parser.hasAzimuth, hasTime: parser.hasTime, labels: parser.labels,
    };
    parser.close();
  }
  return { cancelled, samples: cols.n, columns: cols.trimmed(), capMessage, linesNotRead, error, ...info };
}
