/**
 * Disposal shared by every object that owns wasm memory (trackers, live
 * fits, parsers): close() frees it at once, `[Symbol.dispose]` does the same
 * for `using`, and a FinalizationRegistry frees what the caller forgot when
 * the object is garbage-collected (later, at the collector's pace: close()
 * or `using` stays the way to bound memory).
 * @module magcal/dispose
 */

/**
 * `Symbol.dispose` where the runtime has it (Node 20, Chromium 134+), else
 * the registered symbol transpilers' `using` helpers look for (esbuild,
 * TypeScript's tslib fallback).
 * @type {symbol}
 */
export const disposeSymbol = /** @type {any} */ (Symbol).dispose ?? Symbol.for('Symbol.dispose');
/** @type {symbol} */
export const asyncDisposeSymbol = /** @type {any} */ (Symbol).asyncDispose ?? Symbol.for('Symbol.asyncDispose');

let finalized = 0;
const registry = typeof FinalizationRegistry === 'function'
  ? new FinalizationRegistry((/** @type {{delete: () => void}} */ handle) => {
    finalized++;
    try {
      handle.delete();
    } catch {
      /* already freed, or its module aborted */
    }
  })
  : null;

/**
 * Ties an Embind handle's lifetime to `owner`: freed by `release()` (close)
 * or, if the owner is collected first, by the registry. `owner` gets
 * `[Symbol.dispose]` = its close(). The handle must not reference `owner`.
 * @template {{close: () => void}} T
 * @param {T} owner
 * @param {{delete: () => void}} handle
 * @returns {T}
 */
export function own(owner, handle) {
  registry?.register(owner, handle, owner);
  Object.defineProperty(owner, disposeSymbol, { value: owner.close, enumerable: false, configurable: true, writable: true });
  return owner;
}

/**
 * The owner is closing: frees its handle now and forgets the registration.
 * @param {object} owner @param {{delete: () => void}} handle
 */
export function release(owner, handle) {
  registry?.unregister(owner);
  handle.delete();
}

/** Handles freed by the registry so far (for tests and leak hunting). */
export function finalizedCount() {
  return finalized;
}
