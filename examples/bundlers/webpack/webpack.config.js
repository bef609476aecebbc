// Nothing for magcal: webpack 5 follows the package's new URL(...,
// import.meta.url) patterns (the wasm as an asset, the worker as a chunk)
// and its dynamic import of the simulator's module by itself.
import { fileURLToPath } from 'node:url';

export default {
  entry: './main.js',
  output: { path: fileURLToPath(new URL('dist/', import.meta.url)), clean: true },
  devtool: false,
};
