// The repository's server for the calibration page, which lives in js/app/
// (the same files `npx magcal app` serves from an installed package). Serves
// the repository root on 127.0.0.1 (Web Serial needs a secure context, and
// 127.0.0.1 is one) with the MIME types wasm and ES modules need, through
// the package's own server (js/src/cli/app.js). /examples/browser/… is
// redirected to /js/app/… unless the served tree has that path (an older
// tree served with MAGCAL_APP_ROOT still has its page there).
// Usage: node examples/browser/serve.mjs [root] [port]   (defaults: repo root, 8080)
import { resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { startServer as serve } from '../../js/src/cli/app.js';

const repo = fileURLToPath(new URL('../..', import.meta.url));

/**
 * Starts the server; resolves to {url, close()}.
 * @param {{root?: string, port?: number, host?: string}} [options]
 */
export function startServer({ root = repo, port = 8080, host = '127.0.0.1' } = {}) {
  const fallback = (path) => (path.startsWith('/examples/browser/') ? `/js/app/${path.slice('/examples/browser/'.length)}` : null);
  return serve({ root, port, host, fallback });
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const { url } = await startServer({ root: process.argv[2], port: Number(process.argv[3] ?? 8080) });
  console.log(`serving on ${url}/js/app/  (Ctrl+C to stop)`);
}
