/**
 * Errors thrown by every function of the package.
 *
 * The codes are the C API's status names without the prefix, in the core's
 * pinned numeric order (core/include/magcal/status.hpp): code strings are
 * stable, so callers switch on `err.code`, never on the message.
 * @module magcal/errors
 */
import description from './generated/description.js';

/**
 * Status names indexed by the core's numeric status code (the core's table,
 * written into src/generated/description.js by the build).
 * @type {readonly string[]}
 */
export const STATUS_NAMES = Object.freeze(/** @type {string[]} */ (description.statuses));

/**
 * An error with a stable `code` (one of {@link STATUS_NAMES} except 'OK').
 * `details` carries extra context, e.g. the samples a parser chunk produced
 * before a limit was hit.
 */
export class MagcalError extends Error {
  /**
   * @param {string} code status name, e.g. 'TOO_FEW_SAMPLES'
   * @param {string} message what was wrong (which set, which line, which field)
   * @param {object} [details]
   */
  constructor(code, message, details) {
    super(message);
    this.name = 'MagcalError';
    this.code = code;
    if (details !== undefined) this.details = details;
  }
}

/**
 * Throws when a binding result carries a non-zero status; returns it otherwise.
 * @template {{status: number, code: string, message: string}} T
 * @param {T} r
 * @returns {T}
 */
export function check(r) {
  if (r.status !== 0) throw new MagcalError(r.code || STATUS_NAMES[r.status] || 'INTERNAL', r.message);
  return r;
}

/**
 * Shorthand for input checks in the JS layer.
 * @param {string} message
 * @returns {never}
 */
export function invalid(message) {
  throw new MagcalError('INVALID_ARGUMENT', message);
}
