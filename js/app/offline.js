// Offline after one load: the service worker caches the page, the package
// and the wasm under the package's version (?nosw turns it off).
export function registerOffline() {
  if (!('serviceWorker' in navigator) || new URLSearchParams(location.search).has('nosw')) return;
  fetch(new URL('../package.json', import.meta.url)).then((r) => r.json())
    .then((pkg) => navigator.serviceWorker.register(new URL(`./sw.js?v=${encodeURIComponent(pkg.version)}`, import.meta.url)))
    .then(() => navigator.serviceWorker.ready).then(() => (document.body.dataset.offline = 'ready'))
    .catch((e) => { document.body.dataset.offline = `unavailable: ${e.message}`; });
}
