// Service worker of the calibration page: a page loaded once works offline.
// Registered by app.js as sw.js?v=VERSION (the package version), so a new
// package installs a new worker whose cache is named after its version and
// the old caches are deleted. On install it caches the page and every module
// it imports, found by following the import statements and
// `new URL('…', import.meta.url)` references from the entry files (so no
// file list has to be kept in step with the sources), and the wasm.
// Requests are answered from the network while there is one (a changed file
// is seen at once, and the cache is refreshed), from the cache otherwise.

/**
 * The parts of the service worker's global scope used here: the page's type
 * check loads lib.dom, which has no ServiceWorkerGlobalScope (lib.webworker
 * cannot be loaded beside it).
 * @typedef {Event & { waitUntil(p: Promise<unknown>): void }} ExtendableEvent
 * @typedef {ExtendableEvent & { readonly request: Request, respondWith(r: Promise<Response>): void }} FetchEvent
 * @typedef {{ skipWaiting(): Promise<void>, clients: { claim(): Promise<void> },
 *   addEventListener: ((type: 'install' | 'activate', fn: (e: ExtendableEvent) => void) => void)
 *     & ((type: 'fetch', fn: (e: FetchEvent) => void) => void) }} WorkerScope
 */
const worker = /** @type {WorkerScope} */ (/** @type {unknown} */ (self));

const VERSION = new URL(self.location.href).searchParams.get('v') || 'dev';
const CACHE = `magcal-app-${VERSION}`;
const ENTRIES = ['./', './index.html', './app.js', './style.css', './import-worker.js', './calibration-worker.js', '../package.json',
  '../dist/magcal_wasm.wasm', '../dist/magcal_wasm.mjs', '../dist/magcal_sim.mjs'];
const REFS = /(?:import|export)\s[^'"`;]*?from\s*['"]([^'"]+)['"]|import\s*\(\s*['"]([^'"]+)['"]\s*\)|import\s+['"]([^'"]+)['"]|new URL\(\s*['"]([^'"]+)['"]\s*,\s*import\.meta\.url\s*\)/g;

async function precache() {
  const cache = await caches.open(CACHE);
  /** @type {Set<string>} */
  const seen = new Set();
  const entries = new Set(ENTRIES.map((p) => new URL(p, self.location.href).href));
  const queue = [...entries];
  for (let url = queue.shift(); url !== undefined; url = queue.shift()) {
    if (seen.has(url) || new URL(url).origin !== self.location.origin) continue;
    seen.add(url);
    const res = await fetch(url, { cache: 'no-cache' });
    // The entries must be there; a reference found in a module's text may
    // be one the browser never loads (a Node-only file left out of a static build).
    if (!res.ok && entries.has(url)) throw new Error(`service worker: ${url}: HTTP ${res.status}`);
    if (!res.ok) continue;
    await cache.put(url, res.clone());
    if (!/\.m?js$/.test(new URL(url).pathname)) continue;
    const text = await res.text();
    for (const m of text.matchAll(REFS)) {
      const ref = m[1] ?? m[2] ?? m[3] ?? m[4];
      // Type-only imports in JSDoc (import('…d.ts')) are not loaded by a browser.
      if (ref && (ref.startsWith('.') || ref.startsWith('/')) && !ref.endsWith('.d.ts')) queue.push(new URL(ref, url).href);
    }
  }
}

worker.addEventListener('install', (e) => e.waitUntil(precache().then(() => worker.skipWaiting())));
worker.addEventListener('activate', (e) => e.waitUntil((async () => {
  for (const k of await caches.keys()) if (k.startsWith('magcal-app-') && k !== CACHE) await caches.delete(k);
  await worker.clients.claim();
})()));
worker.addEventListener('fetch', (e) => {
  const req = e.request;
  if (req.method !== 'GET' || new URL(req.url).origin !== self.location.origin) return;
  e.respondWith((async () => {
    try {
      const res = await fetch(req);
      if (res.ok && res.type === 'basic') {
        const copy = res.clone();
        caches.open(CACHE).then((c) => c.put(req.url.split('?')[0] === req.url ? req : req.url, copy)).catch(() => {});
      }
      return res;
    } catch (err) {
      const hit = (await caches.match(req, { cacheName: CACHE })) ?? (await caches.match(req.url.split('?')[0], { cacheName: CACHE }));
      if (hit) return hit;
      throw err;
    }
  })());
});
