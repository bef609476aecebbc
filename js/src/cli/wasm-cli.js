/**
 * The C++ CLI (cli/) compiled to wasm (wasm/cli.cmake, dist/magcal_cli.cjs
 * and .wasm), run in this process: it reads and writes files, stdin, stdout
 * and stderr through Node directly (NODERAWFS), so every command it has
 * prints what the native magcal prints. Not part of the page: neither the
 * browser nor createMagcal() loads it.
 * @module magcal/cli/wasm-cli
 */
import fs, { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { isatty } from 'node:tty';
import { needsDatabase } from './sqlite-db.js';

const require = createRequire(import.meta.url);
const dist = new URL('../../dist/', import.meta.url);

/**
 * A session's sets for magcal calibrate SESSION.json, read by the JS
 * package (the session format is the capture's, js/src/capture/), or why
 * there are none.
 * @typedef {{path: string, sets?: {azimuthDeg: number, x: ArrayLike<number>, y: ArrayLike<number>}[], error?: string}} PresetInput
 */

/**
 * NODERAWFS writes stdout and stderr with fs.writeSync on descriptors 1 and 2.
 * A closed pipe (magcal apply ... | head) ends the output quietly, as the
 * native CLI ends by SIGPIPE, not with a write error; a descriptor someone
 * made non-blocking (EAGAIN) is waited for instead of failing the write.
 */
function guardStdioWrites() {
  const writeSync = fs.writeSync;
  const pause = new Int32Array(new SharedArrayBuffer(4));
  fs.writeSync = function guardedWriteSync(/** @type {number} */ fd, /** @type {any[]} */ ...rest) {
    for (;;) {
      try {
        return writeSync.call(fs, fd, ...rest);
      } catch (e) {
        const code = /** @type {any} */ (e).code;
        if ((fd === 1 || fd === 2) && code === 'EPIPE') process.exit(0);
        if ((fd === 1 || fd === 2) && code === 'EAGAIN') Atomics.wait(pause, 0, 0, 1);
        else throw e;
      }
    }
  };
}

/** Copies `text` as a NUL-terminated UTF-8 string into the module's heap. */
function cString(/** @type {any} */ m, /** @type {string} */ text) {
  const bytes = new TextEncoder().encode(text);
  const p = m._malloc(bytes.length + 1);
  m.HEAPU8.set(bytes, p);
  m.HEAPU8[p + bytes.length] = 0;
  return p;
}

/** Hands the preset inputs to the CLI (wasm/cli_session.cpp). @param {any} m @param {PresetInput[]} presets */
function givePresets(m, presets) {
  for (const p of presets) {
    const path = cString(m, p.path);
    if (p.error !== undefined) {
      const msg = cString(m, p.error);
      m._magcal_cli_preset_error(path, msg);
      m._free(msg);
    }
    for (const s of p.sets ?? []) {
      const n = s.x.length;
      const xy = m._malloc(16 * n);
      const heap = new Float64Array(m.HEAPF64.buffer, xy, 2 * n);
      for (let i = 0; i < n; i++) (heap[2 * i] = s.x[i]), (heap[2 * i + 1] = s.y[i]);
      m._magcal_cli_preset_set(path, s.azimuthDeg, xy, n);
      m._free(xy);
    }
    m._free(path);
  }
}

/**
 * Runs the C++ CLI's main with `argv` (the arguments after "magcal").
 * @param {string[]} argv @param {PresetInput[]} [presets]
 * @returns {Promise<number>} the exit status
 */
export async function runWasmCli(argv, presets = []) {
  const create = require(new URL('magcal_cli.cjs', dist).pathname);
  let status = 0;
  const m = await create({
    wasmBinary: readFileSync(new URL('magcal_cli.wasm', dist)),
    thisProgram: 'magcal',
    onExit: (/** @type {number} */ code) => { status = code; },
    // The status goes back to the caller, which may still have work (a
    // flush); the glue's default would end the process here.
    quit: (/** @type {number} */ code, /** @type {unknown} */ toThrow) => { status = code; throw toThrow; },
  });
  // NODERAWFS calls every standard stream a terminal; the CLI asks (a
  // progress line on stderr for large inputs only on a terminal, as natively).
  for (const fd of [0, 1, 2]) m.FS.streams[fd].tty = isatty(fd);
  // At exit the glue closes every stream it has, Node's descriptors 0-2
  // among them, after flushing: they stay open for the rest of this process.
  const closeAll = m.FS.quit;
  m.FS.quit = () => {
    for (const fd of [0, 1, 2]) m.FS.streams[fd] = null;
    closeAll();
  };
  guardStdioWrites();
  givePresets(m, presets);
  // The batch database (wasm/cli_db_node.cpp): sql.js, loaded only when asked for.
  if (needsDatabase(argv)) m.magcalDb = await (await import('./sqlite-db.js')).loadSqliteBridge();
  const ret = m.callMain(argv);
  return typeof ret === 'number' && status === 0 ? ret : status;
}
