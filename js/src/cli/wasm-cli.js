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

/**
 * Runs the C++ CLI's main with `argv` (the arguments after "magcal").
 * @param {string[]} argv
 * @returns {Promise<number>} the exit status
 */
export async function runWasmCli(argv) {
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
  // The batch database (wasm/cli_db_node.cpp): sql.js, loaded only when asked for.
  if (needsDatabase(argv)) m.magcalDb = await (await import('./sqlite-db.js')).loadSqliteBridge();
  const ret = m.callMain(argv);
  return typeof ret === 'number' && status === 0 ? ret : status;
}
