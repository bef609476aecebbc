/**
 * Bytes from any source (a serial port, a socket, a file) into a capture
 * session through the core's stream parser. A source that fails mid-way
 * keeps every complete line it delivered; the partial last line is dropped
 * because a cut-off number still parses (1234 cut to 12).
 * @module magcal/capture/feed
 */
import { MagcalError } from '../errors.js';
import { disposeSymbol, asyncDisposeSymbol } from '../dispose.js';

// At most this many bytes wait for the columns to be confirmed (about 15
// minutes of a 100 Hz "t,x,y" device).
const HOLD_BYTES = 4 * 1024 * 1024;

/** @param {string} v */
const looksLikeHeader = (v) => {
  const fields = v.trim().split(/[\t;, ]+/).filter(Boolean);
  return fields.length >= 2 && fields.every((f) => /^"?[A-Za-z_][\w .()-]*"?$/.test(f));
};

/**
 * One stream's parse state. Events: 'data' {added, samples, rejected},
 * 'rejected' {lines: RejectedLine[]} for newly rejected lines, 'error'
 * {error} (the capture goes on for sample-level problems such as caps),
 * 'close' {reason: 'end' | 'closed' | 'error', error?, samples, rejected}.
 */
export class StreamCapture extends EventTarget {
  /**
   * @param {any} session CaptureSession
   * @param {{parser?: import('../../index.d.ts').StreamParserOptions, skipPartialFirstLine?: boolean, confirmColumns?: boolean}} [options]
   *   confirmColumns: a stream without a header whose lines have 3 or more
   *   fields is held (nothing goes into the session) until
   *   useColumns() names its columns; the core's positional default
   *   (azimuth,x,y) would read a "t,x,y" device as azimuths.
   */
  constructor(session, options = {}) {
    super();
    this.session = session;
    const po = { ...(options.parser || {}) };
    this.confirmColumns = options.confirmColumns === true && po.x === undefined && po.y === undefined;
    /** Bytes fed while the columns wait for confirmation, replayed by useColumns(). @type {Uint8Array[]} */
    this.held = [];
    this.heldBytes = 0;
    /** Bytes held beyond HOLD_BYTES, dropped (counted so the page can say so). */
    this.heldDropped = 0;
    /** True while samples are held for confirmation. */
    this.holding = false;
    const fmt = session.sourceFormat;
    // A reconnected port starts mid-stream, after its header: replay the
    // header learnt earlier so columns chosen by name still resolve.
    this.replayHeader = !!fmt && fmt.header.length > 0;
    if (this.replayHeader && !po.delimiter) po.delimiter = fmt.delimiter;
    this.parser = session.magcal.createStreamParser(po);
    this.parserOptions = po;
    this.skipping = options.skipPartialFirstLine === true;
    this.firstLine = '';
    this.samples = 0;
    this.rejectedSeen = 0;
    this.closed = false;
    /** Set by close(): the end of the source is then not an 'end'. */
    this.closedByUser = false;
    /** Stops the source (set by whoever reads it). @type {() => void} */
    this.cancel = () => {};
    /** Settles with the 'close' detail when the capture ends. @type {Promise<any>} */
    this.done = Promise.resolve(null);
    /** Text seen until the first data line, to learn the delimiter. */
    this.sniff = /** @type {string | null} */ ('');
    this.delimiter = '';
    this.lastRejectedLine = 0;
    this.lastError = '';
    /** While true, parsed samples are counted in pausedSamples and not added to the session. */
    this.paused = false;
    this.pausedSamples = 0;
    /** The last batch with samples (a raw readout shows its values). @type {any} */
    this.lastBatch = null;
    /** @type {{reason: string, error?: unknown, samples: number, rejected: number} | null} */
    this.result = null;
    const decoder = new TextDecoder();
    this.decode = (/** @type {Uint8Array} */ b) => decoder.decode(b, { stream: true });
    if (this.replayHeader) this.take(this.parser.feed(`${fmt.header.join(fmt.delimiter || ',')}\n`));
  }

  /** Stops reading; resolves to the close detail. Samples so far stay in the session. */
  async close() {
    this.closedByUser = true;
    this.cancel();
    return this.done;
  }

  /** `await using capture = ...`: close() at the end of the scope. */
  async [asyncDisposeSymbol]() {
    await this.close();
  }

  /** @param {string} type @param {object} detail */
  emit(type, detail) {
    this.dispatchEvent(new CustomEvent(type, { detail }));
  }

  /**
   * Feeds one chunk of bytes (or text).
   * @param {Uint8Array | string} chunk
   */
  push(chunk) {
    if (this.closed) return;
    let bytes = typeof chunk === 'string' ? new TextEncoder().encode(chunk) : chunk;
    if (this.skipping) {
      const nl = bytes.indexOf(10);
      if (nl < 0) {
        this.firstLine += this.decode(bytes);
        if (this.firstLine.length > 65536) this.skipping = false;
        return;
      }
      this.firstLine += this.decode(bytes.subarray(0, nl));
      this.skipping = false;
      // A header is kept (a device that resets on open prints it first);
      // anything else may be the tail of a line cut by the connection.
      const head = this.firstLine;
      bytes = bytes.subarray(nl + 1);
      if (looksLikeHeader(head) && !this.replayHeader) this.feedParser(new TextEncoder().encode(`${head}\n`));
    }
    this.feedParser(bytes);
  }

  /** @param {Uint8Array} bytes */
  feedParser(bytes) {
    if (bytes.length === 0) return;
    if (this.sniff !== null) this.sniffDelimiter(bytes);
    if (this.holding) return this.hold(bytes);
    // Until the parser has fixed its columns every byte is kept, so that a
    // layout that needs confirming can be parsed again from its start.
    if (this.confirmColumns) this.hold(bytes, false);
    let batch = null;
    let error = null;
    try {
      batch = this.parser.feed(bytes);
    } catch (e) {
      if (e instanceof MagcalError && e.details?.samples) batch = /** @type {any} */ (e.details.samples);
      error = e;
    }
    if (this.confirmColumns) {
      if (this.unconfirmedLayout(error)) {
        // The samples parsed so far were read with columns nobody chose:
        // none go into the session; useColumns() parses the bytes again.
        this.holding = true;
        this.emit('columns', this.columnsInfo());
        this.emit('held', { bytes: this.heldBytes, dropped: this.heldDropped });
        return;
      }
      if (this.parser.header.length > 0 || this.parser.detected.fields > 0) {
        // A header, or two fields (x,y): the columns are not a guess.
        this.confirmColumns = false;
        this.held = [];
        this.heldBytes = 0;
      }
    }
    if (batch) this.take(batch);
    if (error) this.report(error);
  }

  /**
   * True when the parser fixed its columns by position (no header, 3 or
   * more fields, csv lines) or refused to guess them (4 or more fields).
   * @param {unknown} error
   */
  unconfirmedLayout(error) {
    if (error instanceof MagcalError && error.code === 'INVALID_ARGUMENT' && /no header/.test(error.message)) return true;
    const d = this.parser.detected;
    return this.parser.header.length === 0 && d.format === 'csv' && d.fields >= 3;
  }

  /** @param {Uint8Array} bytes @param {boolean} [tell] */
  hold(bytes, tell = true) {
    const copy = bytes.slice();
    this.held.push(copy);
    this.heldBytes += copy.length;
    // The oldest bytes go first when the user waits very long: counted, never silently.
    while (this.heldBytes > HOLD_BYTES && this.held.length > 1) {
      const old = /** @type {Uint8Array} */ (this.held.shift());
      this.heldBytes -= old.length;
      this.heldDropped += old.length;
    }
    if (tell) this.emit('held', { bytes: this.heldBytes, dropped: this.heldDropped });
  }

  /** What the page shows while the columns wait: delimiter, fields, the first held bytes. */
  columnsInfo() {
    const d = this.parser.detected;
    return { delimiter: d.delimiter || this.delimiter || ',', fields: d.fields, bytes: this.heldBytes };
  }

  /**
   * Names the columns of a held stream (0-based indices or names; azimuth
   * and time may be omitted) and parses everything held with them, then
   * goes on live. Returns the samples added from the held bytes.
   * @param {{x: number | string, y: number | string, azimuth?: number | string, time?: number | string}} columns
   */
  useColumns(columns) {
    const po = { ...this.parserOptions };
    for (const k of ['x', 'y', 'azimuth', 'time']) delete po[k];
    for (const k of /** @type {const} */ (['x', 'y', 'azimuth', 'time'])) if (columns[k] !== undefined && columns[k] !== -1) po[k] = columns[k];
    if (!po.delimiter) po.delimiter = this.columnsInfo().delimiter;
    const fresh = this.session.magcal.createStreamParser(po);
    this.parser.close();
    this.parser = fresh;
    this.parserOptions = po;
    this.confirmColumns = false;
    this.holding = false;
    this.rejectedSeen = 0;
    this.lastRejectedLine = 0;
    const held = this.held;
    this.held = [];
    this.heldBytes = 0;
    // A dropped head leaves the first held chunk mid-line: skip to its first newline.
    if (this.heldDropped > 0 && held.length) {
      const nl = held[0].indexOf(10);
      held[0] = nl < 0 ? new Uint8Array(0) : held[0].subarray(nl + 1);
    }
    const before = this.samples;
    for (const b of held) this.feedParser(b);
    return this.samples - before;
  }

  /** @param {Uint8Array} bytes */
  sniffDelimiter(bytes) {
    this.sniff += new TextDecoder().decode(bytes.subarray(0, 4096));
    for (const line of /** @type {string} */ (this.sniff).split('\n').slice(0, -1)) {
      const l = line.trim();
      if (l && !l.startsWith('#')) {
        this.delimiter = delimiterOf(l);
        this.sniff = null;
        return;
      }
    }
    if (/** @type {string} */ (this.sniff).length > 65536) this.sniff = null;
  }

  /**
   * Hands a parsed batch to the session and reports new rejects.
   * @param {import('../../index.d.ts').ParsedBatch} batch
   */
  take(batch) {
    if (!this.session.sourceFormat && this.parser.header.length > 0 && !this.replayHeader) {
      const delim = this.parserOptions.delimiter || this.delimiter || ',';
      this.session.setSourceFormat({ header: [...this.parser.header], delimiter: delim });
    }
    let added = 0;
    if (batch.count > 0 && this.paused) {
      // Paused (a full turn done, or the user's Pause): read, counted, not recorded.
      this.pausedSamples += batch.count;
      this.lastBatch = batch;
      this.emit('paused', { samples: this.pausedSamples });
    } else if (batch.count > 0) {
      try {
        added = this.session.addSamples({ x: batch.x, y: batch.y, t: batch.t, azimuthDeg: batch.azimuthDeg });
      } catch (e) {
        added = e instanceof MagcalError && e.details && typeof e.details.accepted === 'number' ? e.details.accepted : 0;
        this.report(e);
      }
    }
    this.samples += added;
    if (batch.count > 0) this.lastBatch = batch;
    const rejected = this.parser.rejectedCount;
    if (rejected > this.rejectedSeen) {
      const lines = this.parser.rejected.filter((/** @type {any} */ r) => r.line > this.lastRejectedLine);
      if (lines.length) this.lastRejectedLine = lines[lines.length - 1].line;
      this.rejectedSeen = rejected;
      this.emit('rejected', { lines, rejected });
    }
    if (batch.count > 0) this.emit('data', { added, samples: this.samples, rejected });
  }

  /** @param {unknown} error */
  report(error) {
    const key = error instanceof Error ? error.message : String(error);
    // A cap stays reached for every later chunk: say it once.
    if (key === this.lastError) return;
    this.lastError = key;
    this.emit('error', { error });
  }

  /**
   * Ends the stream. `flush` parses a last line without a newline (a file's
   * end); a port that was closed or lost drops it (it may be cut off).
   * @param {'end' | 'closed' | 'error'} reason @param {unknown} [error]
   */
  finish(reason, error) {
    if (this.closed) return /** @type {any} */ (this.result);
    this.closed = true;
    if (reason === 'end') {
      try {
        this.take(this.parser.finish());
      } catch (e) {
        this.report(e);
      }
    } else {
      this.parser.close();
    }
    this.session.flushCoverage();
    this.result = { reason, samples: this.samples, rejected: this.parser.rejectedCount };
    // Bytes still waiting for their columns are not samples: say how many.
    if (this.holding) this.result.heldBytes = this.heldBytes + this.heldDropped;
    if (error !== undefined) this.result.error = error;
    if (reason === 'error') this.emit('error', { error });
    this.emit('close', this.result);
    return this.result;
  }
}

/**
 * The delimiter the core's parser picks for a line (its rule: tab, then
 * ';', then ',', else spaces); the parser does not report it, and a header
 * replayed on reconnect must use the same one.
 * @param {string} line
 */
function delimiterOf(line) {
  return line.includes('\t') ? '\t' : line.includes(';') ? ';' : line.includes(',') ? ',' : ' ';
}

/**
 * Reads a web ReadableStream or any async iterable of byte/text chunks
 * into a StreamCapture until it ends, fails or `capture.closed` is set.
 * @param {StreamCapture} capture
 * @param {ReadableStream<Uint8Array> | AsyncIterable<Uint8Array | string>} source
 * @param {{flushAtEnd: boolean}} how
 * @returns {Promise<{reason: string, error?: unknown, samples: number, rejected: number}>}
 */
export async function pump(capture, source, how) {
  try {
    if (source && typeof (/** @type {any} */ (source)).getReader === 'function') {
      const reader = /** @type {ReadableStream<Uint8Array>} */ (source).getReader();
      capture.cancel = () => reader.cancel().catch(() => {});
      try {
        for (;;) {
          const { value, done } = await reader.read();
          if (done || capture.closed) break;
          capture.push(value);
        }
      } finally {
        try { reader.releaseLock(); } catch { /* a pending read keeps the lock; the port close releases it */ }
      }
    } else {
      for await (const chunk of /** @type {AsyncIterable<Uint8Array | string>} */ (source)) {
        if (capture.closed) break;
        capture.push(typeof chunk === 'string' ? chunk : new Uint8Array(chunk.buffer, chunk.byteOffset, chunk.byteLength));
      }
    }
  } catch (e) {
    return capture.finish(capture.closedByUser ? 'closed' : 'error', e);
  }
  return capture.finish(capture.closedByUser ? 'closed' : how.flushAtEnd ? 'end' : 'closed');
}
