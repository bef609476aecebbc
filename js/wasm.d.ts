// Type of `magcal/wasm` (dist/magcal_wasm.wasm). Bundlers turn the import of
// a .wasm asset into its URL (esbuild's file loader, Vite's ?url, webpack's
// asset/resource), which createMagcal({ wasmUrl }) takes. In Node, resolve
// the path instead: createRequire(import.meta.url).resolve('magcal/wasm').
declare const wasmUrl: string;
export default wasmUrl;
