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
  [
    // webpack 5.114's own minifier (its production default) folds the two
    // pops into del(ptr) -> destructors.pop()(destructors.pop()), which calls
    // the pointer: "e.pop(...) is not a function" on the first call with a
    // string argument. One splice of the pair leaves it nothing to reorder.
    'run destructors in pairs',
    'function runDestructors(destructors){while(destructors.length){var ptr=destructors.pop();var del=destructors.pop();del(ptr)}}',
    'function runDestructors(destructors){while(destructors.length){var pair=destructors.splice(-2,2);pair[0](pair[1])}}',
  ],
  [
    // The same minifier turns this if/else into a conditional expression and
    // prints the if-branch (with ensureOverloadTable inlined) as a block:
    // "Unexpected token '('" in the bundle. A throw statement (what
    // throwBindingError does) cannot become an expression, so the if stays.
    'keep exposePublicSymbol an if statement',
    'if(undefined===numArguments||undefined!==Module[name].overloadTable&&undefined!==Module[name].overloadTable[numArguments]){throwBindingError("Cannot register public name \'"+name+"\' twice")}',
    'if(undefined===numArguments||undefined!==Module[name].overloadTable&&undefined!==Module[name].overloadTable[numArguments]){throw new BindingError("Cannot register public name \'"+name+"\' twice")}',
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
