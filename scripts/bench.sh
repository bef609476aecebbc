#!/usr/bin/env bash
# The benchmark in one session: the native core (bench/magcal_bench), the
# same rows in wasm under Node with the wasm/native ratio (js/bench/bench.mjs),
# and end to end on an 8 x 100,000-sample capture (11 MB CSV): the native
# CLI, the Node CLI, and the peers a user would write instead
# (bench/peer_opencv.py: NumPy + OpenCV; bench/peer_node.mjs: the wasm
# package), printed as one table with the ratio to the native CLI. Also the
# wasm's size by section (wasm-objdump -h). Prints the load average before
# and after: on a shared machine, compare figures only within one run.
#
# Installs what only the benchmark needs (Debian: libbenchmark-dev,
# python3-numpy, python3-opencv, wabt, hyperfine, libopencv-dev for the
# cv::fitEllipse rows) through scripts/setup.sh; none of it is a test
# dependency.
# Env: MAGCAL_BENCH_BUILD_DIR (default build-bench), MAGCAL_BENCH_CPU=1
# (time by CPU clocks instead of the wall clock), MAGCAL_BENCH_QUICK=1,
# MAGCAL_BENCH_NO_INSTALL=1, MAGCAL_BENCH_SKIP_WASM_BUILD=1 (use js/dist as is).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${MAGCAL_BENCH_BUILD_DIR:-$root/build-bench}
py=/usr/bin/python3  # Debian's, where python3-opencv is installed
cpu=(); [ "${MAGCAL_BENCH_CPU:-}" = 1 ] && cpu=(--cpu)
quick=(); [ "${MAGCAL_BENCH_QUICK:-}" = 1 ] && quick=(--quick)
runs=10; [ "${MAGCAL_BENCH_QUICK:-}" = 1 ] && runs=3

if [ "${MAGCAL_BENCH_NO_INSTALL:-}" != 1 ]; then
  MAGCAL_EXTRA_PACKAGES="libbenchmark-dev libopencv-dev python3-numpy python3-opencv wabt hyperfine emscripten" \
    bash "$root/scripts/setup.sh" --main
fi

echo "bench: $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) (start)"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DMAGCAL_BUILD_BENCH=ON -DMAGCAL_BUILD_TESTS=OFF \
  -DMAGCAL_BUILD_EXAMPLES=OFF -DMAGCAL_BUILD_EVAL=OFF >/dev/null
cmake --build "$build" --target magcal_bench magcal_cli -j2 >/dev/null
[ "${MAGCAL_BENCH_SKIP_WASM_BUILD:-}" = 1 ] || bash "$root/scripts/build-wasm.sh" >/dev/null
bench=$build/bench/magcal_bench
cli=$build/bin/magcal
[ -x "$bench" ] && [ -x "$cli" ] || { echo "bench: magcal_bench or the CLI did not build" >&2; exit 1; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
capture=$tmp/capture.csv
"$cli" simulate --samples 100000 --drift 10 >"$capture"
echo "capture: $(stat -c %s "$capture") bytes, $(($(wc -l <"$capture") - 1)) samples"

echo
echo "## Native core and wasm in Node (median per call; wasm/native per row)"
node "$root/js/bench/bench.mjs" "$bench" "${cpu[@]}" "${quick[@]}"

echo
echo "## End to end on the capture (mean of $runs runs after 2 warm-ups; ratio to the native CLI)"
node_cli=$root/js/bin/magcal.js
declare -a names cmds
names+=("native CLI: magcal calibrate (default)"); cmds+=("$cli calibrate $capture")
names+=("native CLI: magcal calibrate --document"); cmds+=("$cli calibrate $capture --document")
names+=("Node CLI (wasm): magcal calibrate (default)"); cmds+=("node $node_cli calibrate $capture")
names+=("Node CLI (wasm): magcal calibrate --document"); cmds+=("node $node_cli calibrate $capture --document")
names+=("peer: NumPy loadtxt + OpenCV fitEllipse per azimuth + the document's averages"); cmds+=("$py $root/bench/peer_opencv.py $capture --repeat 0")
mean_ms() {  # hyperfine when present, else a loop around date
  if command -v hyperfine >/dev/null; then
    hyperfine -N -w 2 -r "$runs" --export-json "$tmp/h.json" "$1" >/dev/null 2>&1 &&
      node -e 'const r=require(process.argv[1]).results[0];console.log((r.mean*1e3).toFixed(1),(r.min*1e3).toFixed(1),(r.max*1e3).toFixed(1))' "$tmp/h.json"
  else
    local s e; s=$(date +%s%N)
    for _ in $(seq "$runs"); do $1 >/dev/null; done
    e=$(date +%s%N); echo "$(((e - s) / runs / 1000000)) - -"
  fi
}
echo "| pipeline | mean ms | min-max ms | / native default |"
echo "|---|---|---|---|"
base=""
for i in "${!names[@]}"; do
  mean="" lo="" hi=""
  read -r mean lo hi < <(mean_ms "${cmds[$i]}") || true
  if [ -z "$mean" ]; then
    echo "| ${names[$i]} | failed (run it alone to see why) | | |"
    continue
  fi
  [ -z "$base" ] && base=$mean
  echo "| ${names[$i]} | $mean | $lo-$hi | $(node -e "console.log(($mean/$base).toFixed(2))") |"
done
echo
echo "## The Node CLI against the native one, and start-up (magcal --version)"
MAGCAL_BENCH_RUNS=$runs bash "$root/scripts/bench-cli.sh" "$cli"
echo
echo "In-process stages (median of 5 runs after a warm-up):"
"$py" "$root/bench/peer_opencv.py" "$capture" --repeat 5 "${cpu[@]}"
node "$root/bench/peer_node.mjs" "$capture" --repeat 5 "${cpu[@]}"

echo
echo "## The web payload"
wasm=$root/js/dist/magcal_wasm.wasm glue=$root/js/dist/magcal_wasm.mjs
echo "wasm $(stat -c %s "$wasm") B (gzip -9 $(gzip -9 -c "$wasm" | wc -c) B), glue $(stat -c %s "$glue") B (gzip -9 $(gzip -9 -c "$glue" | wc -c) B)"
if command -v wasm-objdump >/dev/null; then
  echo "sections (wasm-objdump -h):"
  wasm-objdump -h "$wasm" | sed -n '/Sections:/,$p' | tail -n +2
fi
echo
echo "bench: load average $(cut -d' ' -f1-3 /proc/loadavg) (end)"
