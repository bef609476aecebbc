import { defineConfig } from 'vite';

export default defineConfig({
  // Top-level await in main.js and in the glue.
  build: { target: 'es2022' },
  optimizeDeps: { esbuildOptions: { target: 'es2022' } },
});
