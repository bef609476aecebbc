// The package's calibration worker, started from the page's own folder so
// that the service worker (scope: this folder) also serves it offline.
import '../src/worker/web-worker.js';
