// Generic Rollup set-up for a browser app, nothing for magcal: packages
// resolved with their "browser" export conditions, new URL(..., import.meta.url)
// assets (the glue's wasm) emitted by @web/rollup-plugin-import-meta-assets.
// Rollup does not follow new Worker(new URL(...)), so the worker script is a
// second input, as for any worker (main.js passes its URL).
import { nodeResolve } from '@rollup/plugin-node-resolve';
import { importMetaAssets } from '@web/rollup-plugin-import-meta-assets';

export default {
  input: { main: 'main.js', 'magcal-worker': 'magcal/worker/script' },
  output: { dir: 'dist', format: 'es', entryFileNames: '[name].js' },
  plugins: [nodeResolve({ browser: true }), importMetaAssets()],
};
