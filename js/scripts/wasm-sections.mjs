// Where a .wasm's bytes are: section sizes, and with a symbol map
// (emcc --emit-symbol-map: index:name lines) the code by function and by
// area (the name patterns below), raw and gzip -9 of each area's bodies.
//   node js/scripts/wasm-sections.mjs js/dist/magcal_wasm.wasm [js/dist/magcal_wasm.symbols] [--top N]
import { readFileSync } from 'node:fs';
import { gzipSync } from 'node:zlib';

const args = process.argv.slice(2);
const top = args.includes('--top') ? Number(args[args.indexOf('--top') + 1]) : 0;
const [wasmPath, symPath] = args.filter((a, i) => !a.startsWith('--') && args[i - 1] !== '--top');
const b = readFileSync(wasmPath);
let p = 8;
const leb = () => {
  let r = 0, s = 0, c;
  do { c = b[p++]; r |= (c & 0x7f) << s; s += 7; } while (c & 0x80);
  return r >>> 0;
};
const NAMES = ['custom', 'type', 'import', 'function', 'table', 'memory', 'global', 'export', 'start', 'element', 'code', 'data', 'datacount'];
const sections = [];
let imported = 0, bodies = [];
while (p < b.length) {
  const id = b[p++], size = leb(), start = p;
  let name = NAMES[id] ?? `id${id}`;
  if (id === 0) { const n = leb(); name = `custom:${b.subarray(p, p + n).toString()}`; }
  if (id === 2) {
    p = start;
    for (let n = leb(), i = 0; i < n; i++) {
      for (let k = 0; k < 2; k++) { const len = leb(); p += len; } // module and field names
      const kind = b[p++];
      if (kind === 0) { leb(); imported++; } else if (kind === 1) { p++; const f = leb(); leb(); if (f & 1) leb(); } else if (kind === 2) { const f = leb(); leb(); if (f & 1) leb(); } else if (kind === 3) { p += 2; }
    }
  }
  if (id === 10) {
    p = start;
    for (let n = leb(), i = 0; i < n; i++) { const sz = leb(); bodies.push({ index: imported + i, at: p, size: sz }); p += sz; }
  }
  sections.push({ name, size: size + 1 + (size < 128 ? 1 : size < 16384 ? 2 : 3) });
  p = start + size;
}
const gz = (buf) => gzipSync(buf, { level: 9 }).length;
console.log(`${wasmPath}: ${b.length} B, gzip -9 ${gz(b)} B`);
for (const s of sections) console.log(`  ${s.name.padEnd(24)} ${String(s.size).padStart(8)} B`);
if (!symPath) process.exit(0);

const names = new Map(readFileSync(symPath, 'utf8').split('\n').filter(Boolean).map((l) => {
  const i = l.indexOf(':');
  return [Number(l.slice(0, i)), l.slice(i + 1)];
}));
// Areas by mangled-name pattern, first match wins (Itanium mangling: the
// namespace and class names appear as length-prefixed words).
const AREAS = [
  ['embind registrations and glue', /emscripten|embind|_Emval|__getTypeName|8internal|BindingType|wire/i],
  ['verify', /verify|Verif/],
  ['centre models (azimuth offset, drift)', /AzimuthOffset|CentreDrift|centre_drift|azimuth_offset|DenseSolver|joint/i],
  ['parser, fast_float, time stamps', /[Pp]arse|fast_float|Grouper|iso8601|Delimiter|Column/],
  ['tracker', /[Tt]racker|Smooth/],
  ['calibration and report', /[Cc]alibrat|[Rr]eport|Quality|Grade|predict/],
  ['ellipse and circle fits, coverage, turns', /[Ee]llipse|[Cc]ircle|[Cc]overage|Turn|[Ff]it|moments/],
  ['Eigen (solvers, decompositions, products)', /Eigen/],
  ['libc++ (strings, streams, containers)', /^_ZNSt|^_ZNKSt|std3__2|^_ZSt/],
  ['libc, malloc, printf, math', /^(dl|em)?(malloc|free|calloc|realloc|printf|vfprintf|fmt_|pop_arg|memcpy|memset|strlen|sbrk|frexp|log|exp|pow|sin|cos|atan|sqrt|scalbn|strto|__)/],
];
const areaOf = (n) => (AREAS.find(([, re]) => re.test(n)) ?? ['other'])[0];
const byArea = new Map();
for (const f of bodies) {
  const n = names.get(f.index) ?? `(function ${f.index})`;
  f.name = n;
  const a = areaOf(n);
  const e = byArea.get(a) ?? { raw: 0, parts: [], count: 0 };
  e.raw += f.size; e.count++; e.parts.push(b.subarray(f.at, f.at + f.size));
  byArea.set(a, e);
}
const code = bodies.reduce((s, f) => s + f.size, 0);
console.log(`\ncode by area (${bodies.length} functions, ${code} B; gzip of each area's bodies alone, so the column does not add up to the file's):`);
for (const [a, e] of [...byArea].sort((x, y) => y[1].raw - x[1].raw))
  console.log(`  ${a.padEnd(44)} ${String(e.count).padStart(5)} fns ${String(e.raw).padStart(8)} B ${String(gz(Buffer.concat(e.parts))).padStart(8)} B gzip`);
if (top) {
  console.log(`\nlargest ${top} functions:`);
  for (const f of [...bodies].sort((x, y) => y.size - x.size).slice(0, top)) console.log(`  ${String(f.size).padStart(7)} B  ${areaOf(f.name).slice(0, 20).padEnd(20)} ${f.name.slice(0, 110)}`);
}
