// The types of this module are the published ones, js/worker-script.d.ts
// (`magcal/worker/script`: imported for its side effect, it exports nothing).
// TypeScript resolves an import of './worker/web-worker.js' to this file
// first, so the page's type check (js/app/tsconfig.json) does not check the
// worker's JavaScript and the Emscripten glue it imports.
export * from '../../worker-script.js';
