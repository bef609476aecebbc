#!/usr/bin/env bash
# The Node CLI against the native one, end to end, in one run: magcal
# calibrate (default and --document) of an 8 x 100,000-sample capture (11 MB
# CSV, made by the native `magcal simulate --samples 100000 --drift 10`) and
# magcal --version (start-up alone), with hyperfine (-N, 2 warm-ups). The
# Node CLI is js/bin/magcal.js running the C++ CLI compiled to wasm
# (js/dist/magcal_cli.wasm, wasm/cli.cmake). Prints the load average before
# and after: on a shared machine, compare figures within one run only.
# Usage: scripts/bench-cli.sh [NATIVE_CLI] (default build/bin/magcal; called
# by scripts/bench.sh with its own build). Env: MAGCAL_BENCH_RUNS (10).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cli=${1:-$root/build/bin/magcal}
runs=${MAGCAL_BENCH_RUNS:-10}
node_cli=$root/js/bin/magcal.js
[ -x "$cli" ] || { echo "bench-cli: $cli is not an executable native magcal (cmake --build build)" >&2; exit 1; }
[ -f "$root/js/dist/magcal_cli.wasm" ] || { echo "bench-cli: js/dist/magcal_cli.wasm is missing (bash scripts/build-wasm.sh)" >&2; exit 1; }
command -v hyperfine >/dev/null || { echo "bench-cli: needs hyperfine (apt-get install hyperfine)" >&2; exit 1; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
capture=$tmp/capture.csv
"$cli" simulate --samples 100000 --drift 10 >"$capture"
echo "bench-cli: $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) (start)"
echo "capture: $(stat -c %s "$capture") bytes, $(($(wc -l <"$capture") - 1)) samples; node $(node --version)"
# Both must succeed, with the same report (its rounded figures; the JSON's
# last digits may differ: musl's libm in wasm, glibc's natively).
"$cli" calibrate "$capture" >"$tmp/native.txt" && node "$node_cli" calibrate "$capture" >"$tmp/node.txt" ||
  { echo "bench-cli: a CLI failed on the capture" >&2; exit 1; }
cmp -s "$tmp/native.txt" "$tmp/node.txt" ||
  echo "bench-cli: note: the text reports differ in $(diff "$tmp/native.txt" "$tmp/node.txt" | grep -c '^<') line(s)"

# name|native command|Node command
rows=("magcal calibrate (default)|$cli calibrate $capture|node $node_cli calibrate $capture"
      "magcal calibrate --document|$cli calibrate $capture --document|node $node_cli calibrate $capture --document"
      "magcal --version|$cli --version|node $node_cli --version")
stat_ms() {  # mean, min, max in ms of one command
  hyperfine -N -w 2 -r "$runs" --export-json "$tmp/h.json" "$1" >/dev/null 2>&1
  node -e 'const r=require(process.argv[1]).results[0];console.log((r.mean*1e3).toFixed(1),(r.min*1e3).toFixed(1),(r.max*1e3).toFixed(1))' "$tmp/h.json"
}
echo
echo "| command (mean of $runs runs) | native ms (min-max) | Node ms (min-max) | Node / native |"
echo "|---|---|---|---|"
for row in "${rows[@]}"; do
  IFS='|' read -r name nat js <<<"$row"
  read -r nm nlo nhi < <(stat_ms "$nat")
  read -r jm jlo jhi < <(stat_ms "$js")
  echo "| $name | $nm ($nlo-$nhi) | $jm ($jlo-$jhi) | $(node -e "console.log(($jm/$nm).toFixed(2))") |"
done
echo
echo "bench-cli: load average $(cut -d' ' -f1-3 /proc/loadavg) (end)"
