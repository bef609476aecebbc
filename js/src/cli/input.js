/**
 * File (or stdin) -> stream parser, in 64 KiB chunks like the native CLI,
 * with a progress line on stderr for large inputs when stderr is a terminal.
 * @module magcal/cli/input
 */
import { createReadStream, statSync } from 'node:fs';
import { reportLine, reportMore } from './errors.js';
import { UsageError } from './args.js';

export class CliError extends Error {}

const SHOW_REJECTED = 20;
const PROGRESS_FROM_BYTES = 4 << 20;

/** @param {string} path */
export const display = (path) => (path === '-' ? '<stdin>' : path);

/**
 * @param {string} cmd
 * @param {string} path
 * @param {import('../../index.d.ts').Magcal} m
 * @param {object} parserOptions
 * @param {(b: import('../../index.d.ts').ParsedBatch) => void} sink
 */
export async function readSamples(cmd, path, m, parserOptions, sink) {
  let total = 0;
  if (path !== '-') {
    try {
      total = statSync(path).size;
    } catch (e) {
      throw new CliError(`${path}: cannot open: ${/** @type {Error} */ (e).message}`);
    }
  }
  const progress = process.stderr.isTTY && total >= PROGRESS_FROM_BYTES;
  const stream = path === '-' ? process.stdin : createReadStream(path, { highWaterMark: 1 << 16 });
  const parser = m.createStreamParser(parserOptions);
  let read = 0, shown = -1;
  try {
    try {
      for await (const chunk of stream) {
        sink(parser.feed(chunk));
        read += chunk.length;
        const pct = Math.floor((100 * read) / total);
        if (progress && pct !== shown) {
          shown = pct;
          process.stderr.write(`\rmagcal ${cmd}: reading ${display(path)} ${pct}% (${(read / 1048576).toFixed(1)} of ${(total / 1048576).toFixed(1)} MiB)`);
        }
      }
      sink(parser.finish());
    } finally {
      if (progress) process.stderr.write('\r\x1b[K');
    }
  } catch (e) {
    const err = /** @type {any} */ (e);
    // Header-less data whose x and y columns cannot be told: a choice the
    // command line must make, one usage error at its line (cli/input.cpp).
    const usage = err.code === 'INVALID_ARGUMENT' && parser.detected.x < 0;
    report(cmd, path, parser, usage ? parser.lines : 0);
    // The core's message starts with the line this one names already.
    const at = `line ${parser.lines}: `;
    const message = err.message?.startsWith(at) ? err.message.slice(at.length) : err.message;
    if (usage) throw new UsageError(`${display(path)}:${parser.lines}: ${message}: --x N --y N [--azimuth N]`);
    if (err.code && err.code !== 'ENOENT' && err.code !== 'EACCES' && err.code !== 'EISDIR' && !err.syscall)
      throw new CliError(`${display(path)}:${parser.lines}: ${message} (${err.code})`);
    throw new CliError(`${display(path)}: cannot read: ${err.message}`);
  } finally {
    parser.close();
  }
  report(cmd, path, parser);
  return { lines: parser.lines, rejected: parser.rejectedCount, samples: parser.samples, hasAzimuth: parser.hasAzimuth, counts: parser.counts, labels: parser.labels };
}

/** Every rejected line is counted; the first ones are shown with their numbers (but `usageLine`'s, which a usage error stands for). */
function report(cmd, path, parser, usageLine = 0) {
  const rejected = parser.rejected;
  for (const r of rejected.slice(0, SHOW_REJECTED)) if (r.line !== usageLine) reportLine(cmd, path, r.line, r.message, r.code);
  if (parser.rejectedCount > SHOW_REJECTED) reportMore(cmd, path, parser.rejectedCount - SHOW_REJECTED);
}
