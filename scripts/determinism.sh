#!/usr/bin/env bash
# Determinism of the native build: the same input gives byte-identical
# calibration JSON across runs and across optimisation levels. Builds only
# the CLI, at -O0 (build-det-O0/) and at Release -O3 (build-det-O3/, or the
# build MAGCAL_DET_O3_DIR names), runs
# `magcal calibrate --json` on examples/data/capture.csv and on every case of
# tests/data/parity.json (tests/data/*.csv with their option sets), twice at
# -O3, and compares the outputs byte for byte.
# (Native vs wasm parity is enforced separately at 1e-12 relative by
# js/test/parity.test.mjs; see docs/bad-inputs.md.)
# Usage: scripts/determinism.sh            (MAGCAL_JOBS=N to change -j, default 2;
#   MAGCAL_DET_O3_DIR=DIR takes the Release CLI already built in DIR, e.g.
#   the test command's build-ci/, instead of building build-det-O3/)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${MAGCAL_JOBS:-2}

build() {  # dir, extra cmake args...
  local dir=$1
  shift
  cmake -S . -B "$dir" -DMAGCAL_BUILD_TESTS=OFF -DMAGCAL_BUILD_EXAMPLES=OFF "$@" >/dev/null
  cmake --build "$dir" -j"$jobs" --target magcal_cli >/dev/null
}
# -O0 as a unity build (CMake's batches of 8 sources), so Eigen's headers are
# parsed once per batch: the grouping changes which code a file sees, not
# the arithmetic, and the comparison below is what proves it.
build build-det-O0 -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-O0 -DCMAKE_C_FLAGS_DEBUG=-O0 -DCMAKE_UNITY_BUILD=ON
o3=${MAGCAL_DET_O3_DIR:-build-det-O3}
if [ -z "${MAGCAL_DET_O3_DIR:-}" ]; then
  build build-det-O3 -DCMAKE_BUILD_TYPE=Release
elif ! grep -q '^CMAKE_BUILD_TYPE:STRING=Release$' "$o3/CMakeCache.txt" 2>/dev/null || [ ! -x "$o3/bin/magcal" ]; then
  echo "determinism: $o3 holds no Release build of the CLI" >&2
  exit 1
fi

# name|csv|args (space separated): the bundled capture, then the parity cases.
cases=("capture-default|examples/data/capture.csv|" "capture-document|examples/data/capture.csv|--document")
while IFS= read -r line; do cases+=("$line"); done < <(python3 - <<'EOF'
import json
m = json.load(open("tests/data/parity.json"))
for c in m["cases"]:
    print(f"{c['name']}|tests/data/{c['csv']}|{' '.join(c['args'])}")
EOF
)

out=$o3/determinism
rm -rf "$out"
mkdir -p "$out"
fail=0
for c in "${cases[@]}"; do
  IFS='|' read -r name csv args <<<"$c"
  # shellcheck disable=SC2086  # args are space-separated words on purpose
  for run in O0:build-det-O0 "O3a:$o3" "O3b:$o3"; do
    "${run#*:}/bin/magcal" calibrate "$csv" --json $args >"$out/$name.${run%%:*}.json"
  done
  if ! cmp -s "$out/$name.O3a.json" "$out/$name.O3b.json"; then
    echo "determinism: $name differs between two runs of the same -O3 binary" >&2
    fail=1
  elif ! cmp -s "$out/$name.O0.json" "$out/$name.O3a.json"; then
    echo "determinism: $name differs between -O0 and -O3:" >&2
    diff "$out/$name.O0.json" "$out/$name.O3a.json" | head -n 20 >&2 || true
    fail=1
  else
    echo "determinism: $name: identical ($(wc -c <"$out/$name.O3a.json") bytes, -O0 = -O3 = -O3 again)"
  fi
done
exit $fail
