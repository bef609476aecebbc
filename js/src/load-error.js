/**
 * Errors for what the package could not load (the main module's wasm, the
 * simulator's module, a worker script): code 'LOAD_FAILED', a message naming
 * the URL tried, what went wrong there, and the option that chooses it, and
 * `details: {url, option, reason}` for code that reports it.
 * @module magcal/load-error
 */
import { MagcalError } from './errors.js';

/**
 * @param {string} what e.g. 'the wasm module'
 * @param {string} url the URL (or path) tried
 * @param {string} reason what happened there (HTTP status, not wasm, ...)
 * @param {string | null} option the option that sets the URL, e.g. 'createMagcal({ wasmUrl })' (null: none does)
 * @param {string} [hint] one more sentence on what to do
 */
export function loadFailed(what, url, reason, option, hint) {
  const todo = option ? `. Serve the file there or pass its URL as ${option}${hint ? `; ${hint}` : ''}` : hint ? `; ${hint}` : '';
  const msg = `magcal: cannot load ${what} from ${url}: ${reason}${todo}`;
  return new MagcalError('LOAD_FAILED', msg, { url, option, reason });
}

/**
 * A URL as the browser resolved it (absolute: which host, which folder),
 * or as given where there is no page location (Node, bad syntax).
 * @param {string} url
 */
export function absolute(url) {
  try {
    return globalThis.location ? new URL(url, globalThis.location.href).href : url;
  } catch {
    return url;
  }
}

/** First bytes of a response as text a reader recognises ('<!do', '\0asm'). @param {Uint8Array} b */
const head = (b) => Array.from(b.subarray(0, 4), (c) => (c >= 32 && c < 127 ? String.fromCharCode(c) : `\\x${c.toString(16).padStart(2, '0')}`)).join('');

/**
 * Asks the server again what is at `url`, to say why a load failed (the
 * glue's and the browser's own errors name neither the URL nor the status).
 * @param {string} url
 * @param {'wasm' | 'script'} kind what the file should be
 * @param {unknown} [original] the error the load gave, used when the URL answers fine
 * @returns {Promise<string>} the reason
 */
export async function diagnose(url, kind, original) {
  const was = original ? `: ${/** @type {any} */ (original)?.message ?? original}` : '';
  if (typeof fetch !== 'function') return `the load failed${was}`;
  let r;
  try {
    r = await fetch(url, { credentials: 'same-origin' });
  } catch (e) {
    return `the request failed (${/** @type {any} */ (e)?.message ?? e}: no server, a wrong host or a CORS refusal)`;
  }
  if (!r.ok) return `HTTP ${r.status}${r.statusText ? ` ${r.statusText}` : ''}`;
  const type = r.headers.get('content-type') || 'no content-type';
  let bytes = new Uint8Array(0);
  try {
    bytes = new Uint8Array(await r.arrayBuffer());
  } catch {
    /* the body is unreadable: the type alone is reported */
  }
  if (/text\/html/i.test(type) || head(bytes).startsWith('<'))
    return `the server answered HTTP ${r.status} with an HTML page (${type}, starts "${head(bytes)}"), not the ${kind}: it has no file at that URL and sent its fallback page`;
  if (kind === 'wasm' && head(bytes) !== '\\x00asm') return `HTTP ${r.status} gave ${bytes.length} bytes that are not wasm (${type}, start "${head(bytes)}")`;
  if (kind === 'script' && !/javascript|ecmascript/i.test(type))
    return `HTTP ${r.status} with content-type ${type}; a module script needs text/javascript${was}`;
  return `the file is there (HTTP ${r.status}, ${type}) but did not load${was}`;
}
