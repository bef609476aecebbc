/**
 * Checks createMagcal()'s options (where the wasm comes from) and picks the
 * key under which the loaded instance is shared.
 * @module magcal/loader.options
 */
import { invalid } from './errors.js';

/** Where the main module's wasm comes from (one of them at most). */
const SOURCES = ['wasmUrl', 'locateFile', 'wasmBinary'];
const KEYS = [...SOURCES, 'simulator', 'simulatorUrl'];
/** When the simulator's module loads: on loadSimulator() (default), or with the instance. */
const SIMULATOR = ['atStart', 'onDemand'];

/**
 * @typedef {{wasmUrl?: string, locateFile?: (path: string, prefix: string) => string, wasmBinary?: Uint8Array | ArrayBuffer, simulator?: 'atStart' | 'onDemand', simulatorUrl?: string}} LoaderOptions
 */

/**
 * @param {unknown} options
 * @returns {LoaderOptions}
 */
export function loaderOptions(options) {
  if (options === undefined || options === null) return {};
  if (typeof options !== 'object' || Array.isArray(options)) invalid(`createMagcal() options must be an object, got ${typeof options}`);
  const o = /** @type {Record<string, unknown>} */ (options);
  for (const k of Object.keys(o)) if (!KEYS.includes(k)) invalid(`createMagcal(): unknown option '${k}' (known: ${KEYS.join(', ')})`);
  const given = SOURCES.filter((k) => o[k] !== undefined);
  if (given.length > 1) invalid(`createMagcal(): give one of ${SOURCES.join(', ')}, not ${given.join(' and ')}`);
  /** @type {any} */
  const out = {};
  if (o.wasmUrl !== undefined) {
    if (typeof o.wasmUrl !== 'string' && !(o.wasmUrl instanceof URL)) invalid('createMagcal(): wasmUrl must be a string or a URL');
    out.wasmUrl = String(o.wasmUrl);
  }
  if (o.locateFile !== undefined) {
    if (typeof o.locateFile !== 'function') invalid('createMagcal(): locateFile must be a function (path, prefix) => url');
    out.locateFile = o.locateFile;
  }
  if (o.wasmBinary !== undefined) {
    if (!(o.wasmBinary instanceof ArrayBuffer) && !(o.wasmBinary instanceof Uint8Array))
      invalid('createMagcal(): wasmBinary must be an ArrayBuffer or a Uint8Array');
    out.wasmBinary = o.wasmBinary;
  }
  if (o.simulator !== undefined) {
    if (!SIMULATOR.includes(/** @type {any} */ (o.simulator)))
      invalid(`createMagcal(): simulator must be one of ${SIMULATOR.map((v) => `'${v}'`).join(', ')}, got ${JSON.stringify(o.simulator)}`);
    out.simulator = o.simulator;
  }
  if (o.simulatorUrl !== undefined) {
    if (typeof o.simulatorUrl !== 'string' && !(o.simulatorUrl instanceof URL)) invalid('createMagcal(): simulatorUrl must be a string or a URL');
    out.simulatorUrl = String(o.simulatorUrl);
  }
  return out;
}

/**
 * Instances are shared per wasm source: the same URL (or function, or
 * buffer) gives the same instance; no options is the default source.
 * @param {LoaderOptions} o
 * @returns {unknown}
 */
export function instanceKey(o) {
  if (o.wasmUrl !== undefined) return `url:${o.wasmUrl}`;
  return o.locateFile ?? o.wasmBinary ?? 'default';
}

/**
 * The Emscripten module options for createMagcal()'s (checked) options (browser glue).
 * @param {import('./loader.options.js').LoaderOptions} o
 */
export function glueOptions(o) {
  /** @type {Record<string, unknown>} */
  const m = {};
  if (o.wasmUrl !== undefined) {
    const url = o.wasmUrl;
    m.locateFile = (/** @type {string} */ path, /** @type {string} */ prefix) => (path.endsWith('.wasm') ? url : prefix + path);
  }
  if (o.locateFile) m.locateFile = o.locateFile;
  if (o.wasmBinary) m.wasmBinary = o.wasmBinary instanceof Uint8Array ? o.wasmBinary : new Uint8Array(o.wasmBinary);
  return m;
}

