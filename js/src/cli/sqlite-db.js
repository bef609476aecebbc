/**
 * The Node CLI's SQLite: the batch database of `magcal batch --db` and
 * `magcal history` (wasm/cli_db_node.cpp sends its requests here). SQLite
 * is the npm package sql.js (SQLite compiled to wasm), an optional
 * dependency of the package loaded only by the commands that name a
 * database: importing 'magcal' never loads it.
 *
 * sql.js keeps the database in memory: the file is read when opened, and
 * written whole when the C++ asks (the end of a run), to a temporary file
 * beside it that is then renamed over it, so a reader sees the old file or
 * the new one, never part of one. SQLite's own locking does not reach that
 * file: a file that changed since it was read (another writer, the native
 * CLI or a second Node run) is not overwritten, and the run's rows are left
 * in the temporary file, the error naming it (docs/usage.md, "The batch
 * database").
 * @module magcal/cli/sqlite-db
 */
import { accessSync, closeSync, constants, existsSync, fsyncSync, openSync, readFileSync, renameSync, statSync, writeSync } from 'node:fs';
import { dirname } from 'node:path';

/** The file's identity when read, to notice another writer. @param {string} path */
function stamp(path) {
  try {
    const s = statSync(path, { bigint: true });
    return `${s.ino}:${s.size}:${s.mtimeNs}`;
  } catch {
    return 'absent';
  }
}

/** The bridge when sql.js cannot be loaded: every open fails saying why. @param {unknown} e */
function unavailable(e) {
  const why = e && /** @type {any} */ (e).message ? /** @type {any} */ (e).message : String(e);
  const message = `the Node CLI's SQLite (the npm package sql.js, an optional dependency of magcal) is not installed (npm install sql.js): ${why.split('\n')[0]}`;
  return { call: () => ({ error: message }) };
}

/**
 * Loads sql.js and answers the requests of wasm/cli_db_node.cpp: {op:
 * 'open', path, write} -> {handle}; {op: 'exec', handle, sql} (statements
 * without parameters); {op: 'query', handle, sql, params} -> {rows} (one
 * statement, its rows as arrays); {op: 'save', handle}; {op: 'close',
 * handle}. A failure is {error: SQLite's message}.
 * @returns {Promise<{call: (req: any) => any}>}
 */
export async function loadSqliteBridge() {
  let SQL;
  try {
    const initSqlJs = (await import('sql.js')).default;
    SQL = await initSqlJs();
  } catch (e) {
    return unavailable(e);
  }
  /** @type {Map<number, {db: any, path: string, write: boolean, stamp: string}>} */
  const open = new Map();
  let next = 1;
  const get = (/** @type {number} */ h) => {
    const d = open.get(h);
    if (!d) throw new Error(`no database ${h}`);
    return d;
  };
  /** Writes the database over its file: a temporary file, synced, renamed. */
  function save(/** @type {{db: any, path: string, write: boolean, stamp: string}} */ d) {
    if (!d.write) throw new Error('opened read-only');
    const bytes = d.db.export();
    const tmp = `${d.path}.${process.pid}.tmp`;
    const fd = openSync(tmp, 'w');
    try {
      writeSync(fd, bytes);
      fsyncSync(fd);
    } finally {
      closeSync(fd);
    }
    if (stamp(d.path) !== d.stamp)
      throw new Error(`the file changed since this run read it (another writer?): not overwritten; this run's database is ${tmp}`);
    renameSync(tmp, d.path);
    d.stamp = stamp(d.path);
  }
  /** One request; SQLite's and the file system's errors are its answer, {error}. */
  function answer(/** @type {any} */ req) {
    switch (req.op) {
      case 'open': {
        const exists = existsSync(req.path);
        if (!exists && !req.write) return { error: 'unable to open database file' };
        // A file that could not be created fails here, as SQLite's open does natively.
        if (!exists) {
          try {
            accessSync(dirname(req.path) || '.', constants.W_OK);
          } catch {
            return { error: 'unable to open database file' };
          }
        }
        const before = stamp(req.path);
        let bytes;
        try {
          bytes = exists ? readFileSync(req.path) : undefined;
        } catch (e) {
          return { error: `unable to open database file (${/** @type {any} */ (e).code ?? e})` };
        }
        const db = new SQL.Database(bytes);
        const h = next++;
        open.set(h, { db, path: req.path, write: req.write, stamp: before });
        return { handle: h };
      }
      case 'exec':
        get(req.handle).db.exec(req.sql);
        return {};
      case 'query': {
        const st = get(req.handle).db.prepare(req.sql);
        try {
          st.bind(req.params);
          const rows = [];
          while (st.step()) rows.push(st.get());
          return { rows };
        } finally {
          st.free();
        }
      }
      case 'save':
        save(get(req.handle));
        return {};
      case 'close':
        get(req.handle).db.close();
        open.delete(req.handle);
        return {};
      default:
        return { error: `unknown request ${req.op}` };
    }
  }
  return {
    call(/** @type {any} */ req) {
      try {
        return answer(req);
      } catch (e) {
        return { error: String(e && /** @type {any} */ (e).message ? /** @type {any} */ (e).message : e) };
      }
    },
  };
}

/**
 * True when the arguments name a database (--db, or history, which reads
 * one): only then is sql.js loaded.
 * @param {string[]} argv the arguments after "magcal"
 */
export function needsDatabase(argv) {
  return argv[0] === 'history' || argv.some((a) => a === '--db' || a.startsWith('--db='));
}
