// Post-processes Emscripten 3.1.6's ES6 glue (scripts/build-wasm.sh):
//   node js/scripts/patch-glue.mjs IN OUT
// Each patch must match exactly once, so an Emscripten upgrade that changes
// the glue fails the build here instead of shipping an unpatched file.
import { readFileSync, writeFileSync } from 'node:fs';

const [input, output] = process.argv.slice(2);
if (!input || !output) {
  console.error('usage: node patch-glue.mjs IN OUT');
  process.exit(2);
}
let glue = readFileSync(input, 'utf8');

/** [why, exact text, replacement, only for files whose name matches] */
const PATCHES = [
  [
    // The URL the glue fetches the wasm from (its own new URL(..., import.meta.url),
    // rewritten by bundlers, or locateFile's answer) is kept on the module
    // options object, so that a failed load can name it (src/loader.web.js).
    'record the wasm URL',
    '}function getBinary(file){',
    '}Module["wasmFile"]=wasmBinaryFile;function getBinary(file){',
    /magcal_wasm/,
  ],
];

const applied = [];
for (const [why, from, to, only] of PATCHES) {
  if (only && !only.test(input)) continue;
  const n = glue.split(from).length - 1;
  if (n !== 1) {
    console.error(`patch-glue: ${input}: '${why}' expects ${JSON.stringify(from)} once, found ${n} times (Emscripten's glue changed; update js/scripts/patch-glue.mjs)`);
    process.exit(1);
  }
  glue = glue.replace(from, () => to);
  applied.push(why);
}
writeFileSync(output, glue);
console.log(`patch-glue: ${output}: ${applied.length ? applied.join(', ') : 'no patch'}`);
