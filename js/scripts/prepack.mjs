// npm's prepack hook: refuses to pack a package without its wasm build or
// its license (a clean checkout has no dist/; the glue and the .wasm are
// build outputs of scripts/build-wasm.sh, not tracked files; so is the
// simulator's module, magcal_sim.mjs, which the package loads on demand, and
// the CLI's, magcal_cli.cjs and .wasm, which bin/magcal.js runs).
import { copyFileSync, existsSync, statSync, readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

const pkg = fileURLToPath(new URL('..', import.meta.url));
const dist = process.env.MAGCAL_DIST_DIR ?? `${pkg}dist/`;
const problems = [];
for (const f of ['magcal_wasm.wasm', 'magcal_wasm.mjs', 'magcal_sim.mjs', 'magcal_device.mjs', 'magcal_cli.cjs', 'magcal_cli.wasm', 'commands.json', 'magcal.bash', 'version.txt']) {
  const p = `${dist}${f}`;
  if (!existsSync(p)) problems.push(`${p} is missing`);
  else if (statSync(p).size === 0) problems.push(`${p} is empty`);
}
if (!existsSync(`${pkg}LICENSE`)) problems.push(`${pkg}LICENSE is missing`);
else if (existsSync(`${pkg}../LICENSE`) && readFileSync(`${pkg}LICENSE`, 'utf8') !== readFileSync(`${pkg}../LICENSE`, 'utf8'))
  problems.push(`${pkg}LICENSE differs from the repository's LICENSE (copy it again)`);
// The changelog is the repository's (one file, which every change appends
// to); the package gets a copy at pack time rather than a tracked one.
if (existsSync(`${pkg}../CHANGELOG.md`)) copyFileSync(`${pkg}../CHANGELOG.md`, `${pkg}CHANGELOG.md`);
if (!existsSync(`${pkg}CHANGELOG.md`)) problems.push(`${pkg}CHANGELOG.md is missing (it is copied from the repository's CHANGELOG.md)`);
if (problems.length) {
  console.error(`magcal prepack: refusing to pack:\n  ${problems.join('\n  ')}\n` +
    'Build the WebAssembly module first: bash scripts/build-wasm.sh (from the repository root; needs Emscripten, e.g. scripts/setup.sh --full).');
  process.exit(1);
}
