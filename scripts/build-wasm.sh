#!/usr/bin/env bash
# Builds the Embind modules with Debian's Emscripten into build-wasm/ and
# copies them into js/dist/: the main module (magcal_wasm.wasm and its ES6
# glue magcal_wasm.mjs) and the simulator's, loaded on demand (magcal_sim.mjs,
# its wasm inlined); and the C++ CLI for Node (magcal_cli.cjs and .wasm, run
# by js/bin/magcal.js, never by the page; wasm/cli.cmake). Idempotent: reconfigures
# only when there is no cache, rebuilds only what changed.
# Env: MAGCAL_WASM_BUILD_DIR (default build-wasm), MAGCAL_WASM_LINK_OPT (-O3).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${MAGCAL_WASM_BUILD_DIR:-$root/build-wasm}
dist=$root/js/dist

command -v emcmake >/dev/null || { echo "build-wasm: emcmake not found (apt-get install emscripten, or scripts/setup.sh --full)" >&2; exit 1; }

cfg=(-DCMAKE_BUILD_TYPE=Release -DMAGCAL_BUILD_WASM=ON -DMAGCAL_BUILD_TESTS=OFF)
[ -n "${MAGCAL_WASM_LINK_OPT:-}" ] && cfg+=("-DMAGCAL_WASM_LINK_OPT=${MAGCAL_WASM_LINK_OPT}")
mkdir -p "$build"
if [ ! -f "$build/CMakeCache.txt" ] || [ -n "${MAGCAL_WASM_LINK_OPT:-}" ]; then
  # Our toolchain file and emulator replace emcmake's defaults (docs/toolchain.md).
  emcmake cmake -S "$root" -B "$build" \
    -DCMAKE_TOOLCHAIN_FILE="$root/wasm/toolchain.cmake" \
    "-DCMAKE_CROSSCOMPILING_EMULATOR=node;--no-experimental-fetch" \
    "${cfg[@]}" >"$build/configure.log" 2>&1 || { cat "$build/configure.log" >&2; exit 1; }
fi
cmake --build "$build" --target magcal_wasm magcal_sim magcal_device magcal_cli_wasm -j2

# Each file replaces its old copy by a rename, so a test reading js/dist/
# meanwhile sees the old file or the new one, never half of one.
mkdir -p "$dist"
# The glues the bundlers see are post-processed on the way (js/scripts/patch-glue.mjs
# says why); the CLI's CommonJS glue runs in Node only and is copied as built.
for f in magcal_wasm.mjs magcal_wasm.wasm magcal_sim.mjs magcal_device.mjs magcal_cli.cjs magcal_cli.wasm; do
  case $f in
    magcal_wasm.mjs|magcal_sim.mjs|magcal_device.mjs) node "$root/js/scripts/patch-glue.mjs" "$build/wasm/$f" "$dist/.$f.new" >/dev/null ;;
    *) cp "$build/wasm/$f" "$dist/.$f.new" ;;
  esac
  if cmp -s "$dist/.$f.new" "$dist/$f"; then rm -f "$dist/.$f.new"; else mv -f "$dist/.$f.new" "$dist/$f"; fi
done
# The main module's function names (emcc --emit-symbol-map), shipped beside
# the .wasm rather than in it: a trace's wasm-function[N] is index N there.
cmp -s "$build/wasm/magcal_wasm.mjs.symbols" "$dist/magcal_wasm.symbols" || cp "$build/wasm/magcal_wasm.mjs.symbols" "$dist/magcal_wasm.symbols"

# The core's option and report tables as data (js/src/generated/): the JS
# package's JSON reader and writer derive from them.
# describe.mjs loads the package, whose modules import the file it writes:
# on a clean clone a placeholder lets them load until the real one is written.
if [ ! -f "$root/js/src/generated/description.js" ]; then
  mkdir -p "$root/js/src/generated"
  echo 'export default { statuses: [], options: { calibration: [], tracker: [] }, report: [], azimuth: [] };' > "$root/js/src/generated/description.js"
fi
node "$root/js/scripts/describe.mjs"

# The command-line definition the Node CLI reads, and its bash completion:
# the Node CLI's own output (magcal completion bash, cli/completion.cpp), so
# that it completes what that CLI takes.
cmp -s "$root/cli/commands.json" "$dist/commands.json" || cp "$root/cli/commands.json" "$dist/commands.json"
node "$root/js/bin/magcal.js" completion bash >"$dist/magcal.bash.new"
if cmp -s "$dist/magcal.bash.new" "$dist/magcal.bash"; then rm "$dist/magcal.bash.new"; else mv "$dist/magcal.bash.new" "$dist/magcal.bash"; fi
# The Node CLI's answer to --version, saved so that js/bin/magcal.js prints
# it without compiling the CLI module: a version check is a Node start-up
# and a file read. Removed first: with no file, magcal.js asks the module.
rm -f "$dist/version.txt"
node "$root/js/bin/magcal.js" --version >"$dist/version.txt.new"
mv -f "$dist/version.txt.new" "$dist/version.txt"

# Sizes, raw and gzip -9; js/test/size.test.mjs compares them with its budget.
size_of() { stat -c %s "$1"; }
gz_of() { gzip -9 -c "$1" | wc -c; }
w=$dist/magcal_wasm.wasm g=$dist/magcal_wasm.mjs s=$dist/magcal_sim.mjs d=$dist/magcal_device.mjs
wr=$(size_of "$w") wg=$(gz_of "$w") gr=$(size_of "$g") gg=$(gz_of "$g") sr=$(size_of "$s") sg=$(gz_of "$s")
dr=$(size_of "$d") dg=$(gz_of "$d")
cw=$dist/magcal_cli.wasm cg=$dist/magcal_cli.cjs
cr=$(( $(size_of "$cw") + $(size_of "$cg") )) cz=$(( $(gz_of "$cw") + $(gz_of "$cg") ))
printf '{"wasm":{"raw":%d,"gzip":%d},"glue":{"raw":%d,"gzip":%d},"sim":{"raw":%d,"gzip":%d},"device":{"raw":%d,"gzip":%d},"cli":{"raw":%d,"gzip":%d}}\n' "$wr" "$wg" "$gr" "$gg" "$sr" "$sg" "$dr" "$dg" "$cr" "$cz" >"$dist/sizes.json"
printf 'build-wasm: magcal_wasm.wasm %d B (gzip -9 %d B), glue magcal_wasm.mjs %d B (gzip -9 %d B), main module gzip %d B; simulator magcal_sim.mjs %d B (gzip -9 %d B), both gzip %d B\n' \
  "$wr" "$wg" "$gr" "$gg" $((wg + gg)) "$sr" "$sg" $((wg + gg + sg))
printf 'build-wasm: the device protocol magcal_device.mjs %d B (gzip -9 %d B), loaded by magcal/device\n' "$dr" "$dg"
printf 'build-wasm: the Node CLI magcal_cli.wasm + .cjs %d B (gzip -9 %d B), not part of the page\n' "$cr" "$cz"
