/**
 * magcal app: serves the calibration page shipped in the package (app/) on
 * 127.0.0.1 with the MIME types ES modules and wasm need (node:http only),
 * or writes it as a static folder any web server can serve (--build DIR).
 * Web Serial needs a secure context: http://127.0.0.1 and localhost are one,
 * a LAN address is not (serve it over https there).
 * @module magcal/cli/app
 */
import http from 'node:http';
import { createReadStream, readFileSync, existsSync } from 'node:fs';
import { stat, mkdir, cp, writeFile, rm } from 'node:fs/promises';
import { extname, join, normalize, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';
import { spawn } from 'node:child_process';
import { UsageError, toInt } from './args.js';
import { beginCommand, optionValues } from './definition.js';
import { CliError } from './errors.js';

// The wasm build's files a page loads: the main module, the simulator's,
// which loadSimulator() loads when the page simulates, and the device
// protocol's, which magcal/device loads.
const DIST_MODULES = ['magcal_wasm.wasm', 'magcal_wasm.mjs', 'magcal_sim.mjs', 'magcal_device.mjs'];

/** MIME types of the files the page loads. */
export const MIME = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8', '.json': 'application/json', '.wasm': 'application/wasm', '.csv': 'text/csv; charset=utf-8',
  '.png': 'image/png', '.svg': 'image/svg+xml', '.txt': 'text/plain; charset=utf-8', '.map': 'application/json',
  '.webmanifest': 'application/manifest+json', '.ico': 'image/x-icon',
};

/** The package's root folder (js/ in the repository, node_modules/magcal installed). */
const packageRoot = fileURLToPath(new URL('../../', import.meta.url));

/**
 * A static server over `root` on `host`: GET and HEAD only, no listing,
 * nothing outside root. `fallback(path)` may map a missing path to a
 * redirect target. Resolves to {url, port, close()}.
 * @param {{root?: string, port?: number, host?: string, fallback?: (path: string) => string | null}} [options]
 * @returns {Promise<{url: string, port: number, close: () => Promise<void>}>}
 */
export function startServer({ root = packageRoot, port = 8080, host = '127.0.0.1', fallback } = {}) {
  const base = resolve(root);
  const server = http.createServer(async (req, res) => {
    if (req.method !== 'GET' && req.method !== 'HEAD') {
      res.writeHead(405, { allow: 'GET, HEAD' }).end();
      return;
    }
    let path, search;
    try {
      const u = new URL(req.url ?? '/', 'http://x');
      path = decodeURIComponent(u.pathname);
      search = u.search;
    } catch {
      res.writeHead(400).end('bad path');
      return;
    }
    let file = normalize(join(base, path));
    if (file !== base && !file.startsWith(base + sep)) {
      res.writeHead(403).end('outside the served folder');
      return;
    }
    try {
      let s = await stat(file).catch(() => null);
      if (s?.isDirectory()) {
        if (!path.endsWith('/')) {
          res.writeHead(301, { location: `${path}/` }).end();
          return;
        }
        file = join(file, 'index.html');
        s = await stat(file).catch(() => null);
      }
      const to = !s && fallback ? fallback(path) : null;
      if (to) {
        res.writeHead(302, { location: `${to}${search}` }).end();
        return;
      }
      if (!s || !s.isFile()) {
        res.writeHead(404, { 'content-type': 'text/plain; charset=utf-8' }).end(`not found: ${path}`);
        return;
      }
      res.writeHead(200, {
        'content-type': MIME[/** @type {keyof typeof MIME} */ (extname(file).toLowerCase())] ?? 'application/octet-stream',
        'content-length': s.size,
        // Revalidated on every load: a new package version is seen at once
        // (offline use comes from the service worker's cache, not from here).
        'cache-control': 'no-cache',
        'x-content-type-options': 'nosniff',
      });
      if (req.method === 'HEAD') res.end();
      else createReadStream(file).pipe(res);
    } catch (e) {
      res.writeHead(500).end(String(/** @type {Error} */ (e).message));
    }
  });
  return new Promise((ok, fail) => {
    server.once('error', fail);
    server.listen(port, host, () => {
      const addr = /** @type {import('node:net').AddressInfo} */ (server.address());
      const h = host.includes(':') ? `[${host}]` : host;
      ok({
        url: `http://${h}:${addr.port}`, port: addr.port,
        close: () => new Promise((r) => { server.closeAllConnections?.(); server.close(() => r(undefined)); }),
      });
    });
  });
}

/**
 * Writes the static app into `dir`: app/ (the page and its service worker),
 * src/ (the package's browser modules), dist/ (glue and wasm), package.json
 * (the service worker's cache is named after its version), LICENSE, and an
 * index.html that opens app/.
 * @param {string} dir @param {string} [root] the package root
 * @returns {Promise<{files: number, version: string}>}
 */
async function buildStatic(dir, root = packageRoot) {
  const out = resolve(dir);
  if (existsSync(out)) {
    const { readdirSync } = await import('node:fs');
    if (readdirSync(out).length) throw new CliError(`${dir}: exists and is not empty (give a new or empty folder)`);
  }
  for (const f of [...DIST_MODULES.map((m) => `dist/${m}`), 'app/index.html'])
    if (!existsSync(join(root, f))) throw new CliError(`${join(root, f)} is missing (in a checkout: bash scripts/build-wasm.sh)`);
  await mkdir(join(out, 'dist'), { recursive: true });
  const skip = (/** @type {string} */ p) => /[\\/](cli|node_modules)([\\/]|$)/.test(p.slice(root.length)) || /\.node\.js$|node-worker\.js$|serialport\.js$|[\\/]node\.js$/.test(p);
  await cp(join(root, 'app'), join(out, 'app'), { recursive: true });
  await cp(join(root, 'src'), join(out, 'src'), { recursive: true, filter: (p) => !skip(p) });
  for (const f of DIST_MODULES) await cp(join(root, 'dist', f), join(out, 'dist', f));
  const pkg = JSON.parse(readFileSync(join(root, 'package.json'), 'utf8'));
  await writeFile(join(out, 'package.json'), `${JSON.stringify({ name: pkg.name, version: pkg.version, private: true, type: 'module' }, null, 2)}\n`);
  if (existsSync(join(root, 'LICENSE'))) await cp(join(root, 'LICENSE'), join(out, 'LICENSE'));
  await writeFile(join(out, 'index.html'), '<!doctype html><meta charset="utf-8"><title>magcal</title><meta http-equiv="refresh" content="0; url=app/"><a href="app/">magcal calibration app</a>\n');
  let files = 0;
  const { readdirSync, statSync } = await import('node:fs');
  const count = (/** @type {string} */ d) => { for (const e of readdirSync(d)) statSync(join(d, e)).isDirectory() ? count(join(d, e)) : files++; };
  count(out);
  return { files, version: pkg.version };
}

/** Opens `url` in the desktop's browser (best effort). @param {string} url */
function openBrowser(url) {
  const [cmd, args] = process.platform === 'darwin' ? ['open', [url]] : process.platform === 'win32' ? ['cmd', ['/c', 'start', '', url]] : ['xdg-open', [url]];
  const p = spawn(cmd, args, { stdio: 'ignore', detached: true });
  p.on('error', () => process.stderr.write(`magcal app: could not start a browser (${cmd}); open ${url} yourself\n`));
  p.unref();
}

/** @param {string[]} argv */
export async function runApp(argv) {
  // Options and usage: cli/commands.json.
  const a = beginCommand('app', argv);
  if (!a) return 0;
  const v = optionValues(a);
  if (v.build !== undefined) {
    if (v.port !== undefined || v.open || v.host !== undefined) throw new UsageError('--build writes files: it takes no --port, --host or --open');
    if (v.build === '') throw new UsageError('option --build: needs a folder');
    const r = await buildStatic(v.build);
    process.stdout.write(`magcal app: wrote ${r.files} files (magcal ${r.version}) to ${v.build}; serve it with any static web server and open app/ (https, or http on 127.0.0.1/localhost, for Web Serial)\n`);
    return 0;
  }
  const port = v.port === undefined ? 8080 : toInt('port', v.port, 0, 65535);
  const host = v.host ?? '127.0.0.1';
  if (!existsSync(join(packageRoot, 'dist', 'magcal_wasm.wasm'))) throw new CliError(`${join(packageRoot, 'dist', 'magcal_wasm.wasm')} is missing (in a checkout: bash scripts/build-wasm.sh)`);
  let server;
  try {
    server = await startServer({ root: packageRoot, port, host, fallback: (p) => (p === '/' ? '/app/' : null) });
  } catch (e) {
    const err = /** @type {any} */ (e);
    throw new CliError(`cannot listen on ${host}:${port}: ${err.code === 'EADDRINUSE' ? 'the port is in use (try --port 0 for any free one)' : err.message}`);
  }
  const url = `${server.url}/app/`;
  if (!['127.0.0.1', 'localhost', '::1'].includes(host)) process.stderr.write(`magcal app: note: Web Serial works only in a secure context; on ${host} over plain http it is off (use 127.0.0.1, or https)\n`);
  process.stdout.write(`magcal app: serving ${url} (Ctrl+C to stop)\n`);
  if (v.open) openBrowser(url);
  await new Promise((r) => {
    const stop = () => r(undefined);
    process.once('SIGINT', stop);
    process.once('SIGTERM', stop);
  });
  await server.close();
  return 0;
}
