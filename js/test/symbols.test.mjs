// dist/magcal_wasm.symbols (emcc --emit-symbol-map) names the functions of
// the shipped dist/magcal_wasm.wasm: one line per function index, and the
// indices agree with the .wasm (its exports malloc and free, whose minified
// export names the glue maps, are named so at their indices).
import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';

const wasm = readFileSync(new URL('../dist/magcal_wasm.wasm', import.meta.url));
const glue = readFileSync(new URL('../dist/magcal_wasm.mjs', import.meta.url), 'utf8');
const symbols = new Map(readFileSync(new URL('../dist/magcal_wasm.symbols', import.meta.url), 'utf8').trim().split('\n').map((l) => {
  const i = l.indexOf(':');
  return [Number(l.slice(0, i)), l.slice(i + 1)];
}));

/** Function count (imported + defined) and the function exports' indices, from the binary. */
function functions(b) {
  let p = 8, imported = 0, defined = 0;
  const exports = new Map();
  const leb = () => {
    let r = 0, s = 0, c;
    do { c = b[p++]; r |= (c & 0x7f) << s; s += 7; } while (c & 0x80);
    return r >>> 0;
  };
  const name = () => { const n = leb(); const s = b.subarray(p, p + n).toString(); p += n; return s; };
  while (p < b.length) {
    const id = b[p++], size = leb(), end = p + size;
    if (id === 2) for (let n = leb(), i = 0; i < n; i++) {
      name(); name();
      const kind = b[p++];
      if (kind === 0) { leb(); imported++; } else if (kind === 1) { p++; if (leb() & 1) leb(); leb(); } else if (kind === 2) { if (leb() & 1) leb(); leb(); } else p += 2;
    }
    if (id === 3) defined = leb();
    if (id === 7) for (let n = leb(), i = 0; i < n; i++) { const e = name(); const kind = b[p++]; const index = leb(); if (kind === 0) exports.set(e, index); }
    p = end;
  }
  return { total: imported + defined, exports };
}

test('the symbol map names every function of the shipped wasm at its index', () => {
  const { total, exports } = functions(wasm);
  assert.ok(total > 500, `${total} functions`);
  assert.equal(symbols.size, total, 'one name per function');
  for (let i = 0; i < total; i++) assert.ok(symbols.get(i), `function ${i} has a name`);
  // The glue maps its minified export names back: _malloc=Module["asm"]["M"].
  for (const fn of ['malloc', 'free']) {
    const exported = new RegExp(`_${fn}=Module\\["_${fn}"\\]=Module\\["asm"\\]\\["(\\w+)"\\]`).exec(glue)?.[1];
    assert.ok(exported, `the glue exports ${fn}`);
    assert.equal(symbols.get(exports.get(exported)), fn, `export ${exported} is ${fn}`);
  }
  assert.ok([...symbols.values()].some((n) => /^magcal::calibrate\\28/.test(n)), 'the core\'s functions are named');
});
