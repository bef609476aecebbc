// Shared by the tests that load pages in headless Chromium (browser.test.mjs,
// bundlers.test.mjs, tests/browser/): a plain static file server on
// 127.0.0.1 with the MIME types ES modules and wasm need, and the flags
// Debian's Chromium is launched with (no network of its own, no sandbox in
// a container, no GPU).
import { createServer } from 'node:http';
import { readFile } from 'node:fs/promises';
import { join, normalize, sep } from 'node:path';

export const MIME = {
  '.js': 'text/javascript', '.mjs': 'text/javascript', '.wasm': 'application/wasm', '.json': 'application/json',
  '.html': 'text/html', '.css': 'text/css', '.csv': 'text/plain',
};

export const CHROMIUM_FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
  '--disable-sync', '--no-first-run', '--disable-quic'];

/**
 * Serves the files under `root` (a directory's index.html for a path ending
 * in '/'); `pages` maps a path to a page given as text (text/html).
 * Nothing outside `root` is served (403), a missing file is a 404.
 * @param {string} root
 * @param {{pages?: Record<string, string>}} [options]
 * @returns {Promise<{server: import('node:http').Server, url: string, close: () => Promise<void>}>} url ends in '/'
 */
export async function serveStatic(root, { pages = {} } = {}) {
  const base = normalize(root.endsWith(sep) ? root : `${root}${sep}`);
  const server = createServer(async (req, res) => {
    const path = decodeURIComponent(new URL(req.url ?? '/', 'http://x').pathname);
    if (Object.hasOwn(pages, path)) return res.writeHead(200, { 'content-type': 'text/html' }).end(pages[path]);
    const file = normalize(join(base, path.endsWith('/') ? `${path}index.html` : path));
    if (!file.startsWith(base)) return res.writeHead(403).end();
    try {
      const body = await readFile(file);
      res.writeHead(200, { 'content-type': MIME[file.slice(file.lastIndexOf('.'))] ?? 'application/octet-stream' }).end(body);
    } catch {
      res.writeHead(404).end();
    }
  });
  await new Promise((r) => server.listen(0, '127.0.0.1', () => r(undefined)));
  const port = /** @type {import('node:net').AddressInfo} */ (server.address()).port;
  return {
    server,
    url: `http://127.0.0.1:${port}/`,
    // A browser's kept-alive connections would hold close() open.
    close: () => new Promise((r) => {
      server.close(() => r(undefined));
      server.closeAllConnections();
    }),
  };
}
