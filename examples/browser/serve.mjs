// A tiny static server for the example page and the browser test: serves
// a folder on 127.0.0.1 (Web Serial needs a secure context, and 127.0.0.1
// is one) with the MIME types wasm and ES modules need.
// Usage: node examples/browser/serve.mjs [root] [port]   (defaults: repo root, 8080)
import http from 'node:http';
import { createReadStream } from 'node:fs';
import { stat } from 'node:fs/promises';
import { extname, join, normalize, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';

const TYPES = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8', '.json': 'application/json', '.wasm': 'application/wasm', '.csv': 'text/csv; charset=utf-8',
  '.png': 'image/png', '.svg': 'image/svg+xml', '.txt': 'text/plain; charset=utf-8', '.map': 'application/json',
};

/**
 * Starts the server; resolves to {url, close()}.
 * @param {{root?: string, port?: number, host?: string}} [options]
 */
export function startServer({ root = resolve(fileURLToPath(new URL('../..', import.meta.url))), port = 8080, host = '127.0.0.1' } = {}) {
  const base = resolve(root);
  const server = http.createServer(async (req, res) => {
    try {
      const path = decodeURIComponent(new URL(req.url, 'http://x').pathname);
      let file = normalize(join(base, path));
      // Nothing outside the root, whatever the URL says.
      if (file !== base && !file.startsWith(base + sep)) return send(res, 403, 'forbidden');
      let st = await stat(file).catch(() => null);
      if (st?.isDirectory()) {
        if (!path.endsWith('/')) return res.writeHead(301, { Location: `${path}/` }).end();
        file = join(file, 'index.html');
        st = await stat(file).catch(() => null);
      }
      if (!st?.isFile()) return send(res, 404, 'not found');
      res.writeHead(200, { 'Content-Type': TYPES[extname(file)] ?? 'application/octet-stream', 'Content-Length': st.size, 'Cache-Control': 'no-store' });
      if (req.method === 'HEAD') return res.end();
      createReadStream(file).pipe(res);
    } catch {
      send(res, 400, 'bad request');
    }
  });
  return new Promise((ok, fail) => {
    server.once('error', fail);
    server.listen(port, host, () => {
      const { port: p } = /** @type {import('node:net').AddressInfo} */ (server.address());
      ok({ url: `http://${host}:${p}`, close: () => new Promise((r) => server.close(() => r())) });
    });
  });
}

const send = (res, code, text) => res.writeHead(code, { 'Content-Type': 'text/plain' }).end(text);

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const { url } = await startServer({ root: process.argv[2], port: Number(process.argv[3] ?? 8080) });
  console.log(`serving on ${url}/examples/browser/  (Ctrl+C to stop)`);
}
