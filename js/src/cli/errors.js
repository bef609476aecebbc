/**
 * How the CLI reports errors on stderr (cli/errors.cpp, the same objects):
 * as text ("magcal CMD: message") or, with --errors json, one JSON object
 * per error and line: {"command", "code", "message", "file", "line"}
 * ("file" and "line" null when the error is not about a place in a file).
 * @module magcal/cli/errors
 */

/** A failure in the data or a file (exit status 1). */
export class CliError extends Error {}

let format = 'text';
/** @type {string[]} */
const files = [];
const display = (/** @type {string} */ p) => (p === '-' ? '<stdin>' : p);

/** @param {'text' | 'json'} f */
export function setErrorFormat(f) {
  format = f;
}

/** A path the running command reads or writes. @param {string} path */
export function noteFile(path) {
  files.push(display(path));
}

/** @param {string} cmd @param {string} code @param {string} message @param {string | null} file @param {number | null} line */
function emit(cmd, code, message, file, line) {
  process.stderr.write(`${JSON.stringify({ command: cmd, code, message, file, line })}\n`);
}

/**
 * Reports a failure. Messages end with the status name in parentheses when
 * one applies; the JSON form moves it into "code" (else USAGE_ERROR for exit
 * status 2, ERROR). Only the first line of a message is kept in JSON.
 * @param {string} cmd @param {string} message @param {number} status the exit status
 * @returns {number} the exit status
 */
export function fail(cmd, message, status) {
  if (format === 'text') {
    process.stderr.write(`magcal ${cmd}: ${message}\n`);
    return status;
  }
  let text = message.split('\n')[0];
  let code = status === 2 ? 'USAGE_ERROR' : 'ERROR';
  const m = / \(([A-Z_]+)\)$/.exec(text);
  if (m) {
    code = m[1];
    text = text.slice(0, m.index);
  }
  for (const f of files) {
    if (text.length <= f.length + 1 || !text.startsWith(f) || text[f.length] !== ':') continue;
    const rest = text.slice(f.length + 1);
    const ln = /^(\d+):( ?)/.exec(rest);
    if (ln) return emit(cmd, code, rest.slice(ln[0].length), f, Number(ln[1])), status;
    if (rest[0] === ' ') return emit(cmd, code, rest.slice(1), f, null), status;
  }
  emit(cmd, code, text, null, null);
  return status;
}
