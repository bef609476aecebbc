import { defineConfig } from 'vite';

export default defineConfig({
  // Top-level await in main.js and in the glue.
  build: { target: 'es2022' },
  // The dev server's dependency pre-bundling moves magcal's glue and worker
  // script into node_modules/.vite/deps/, away from the wasm and the worker
  // files they find with new URL(..., import.meta.url); serving the package
  // as it is keeps them together (vite build does not need this).
  optimizeDeps: { esbuildOptions: { target: 'es2022' }, exclude: ['magcal'] },
});
