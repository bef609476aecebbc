// esbuild does not follow new URL(..., import.meta.url): the wasm comes in
// through the file loader (import wasmUrl from 'magcal/wasm') and the worker
// script is bundled as a second entry point (magcal/worker/script).
import { build } from 'esbuild';
import { copyFileSync, mkdirSync } from 'node:fs';

mkdirSync('dist', { recursive: true });
await build({
  entryPoints: { main: 'main.js', 'magcal-worker': 'magcal/worker/script' },
  bundle: true,
  format: 'esm',
  target: 'es2022',
  platform: 'browser',
  outdir: 'dist',
  loader: { '.wasm': 'file' },
  assetNames: '[name]-[hash]',
  publicPath: '/',
  logLevel: 'info',
});
copyFileSync('index.html', 'dist/index.html');
