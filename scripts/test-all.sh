#!/usr/bin/env bash
# Every test: installs what is missing, builds in clean folders, runs the
# native suites (plain and ASan+UBSan), Valgrind on the C API tests, the
# determinism check (-O0 vs -O3 CLI), the
# reduced evaluation, the wasm build with the JS tests, and the browser test.
# Exits non-zero on the first failure.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
# Each step's elapsed time, printed as it ends and again at the end, so a
# log shows where the time went.
times=()
step_name=
step_start=$SECONDS
end_step() {
  [ -n "$step_name" ] || return 0
  local took=$((SECONDS - step_start))
  times+=("$(printf '%4d s  %s' "$took" "$step_name")")
  printf '==== %s: %d s\n' "$step_name" "$took"
}
step() {
  end_step
  step_name=$*
  step_start=$SECONDS
  printf '\n==== %s\n' "$*"
}
step "setup (scripts/setup.sh --full)"
bash scripts/setup.sh --full

step "native build (build-ci/)"
rm -rf build-ci
cmake -S . -B build-ci -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build-ci -j"$jobs"
step "native tests (ctest in build-ci/)"
ctest --test-dir build-ci --output-on-failure -j"$jobs"

step "ASan + UBSan build of the C++ and C API tests (build-asan/)"
rm -rf build-asan
# Tests that link an outside program against the library (python, the
# find_package and pkg-config consumers) need an uninstrumented host.
# clang, not g++: the same ASan + UBSan checks (clang's UBSan adds the enum
# range check) compile in well under half g++'s time on Eigen's templates.
# -O1: Eigen code compiles several times faster than at -O2 under ASan, and
# the instrumented tests stay quick to run. -g1: line tables, all a
# sanitizer's stack trace needs; full debug info was a third of the compile.
# A unity build (CMake's batches of 8 sources per target): each batch parses
# Eigen and instantiates its templates once instead of eight times. build-ci/
# stays one file per translation unit, so a missing #include still fails
# there. MAGCAL_BUILD_EVAL=OFF: the evaluation tool, which no test runs (the
# library the tests link is still built).
CC=clang CXX=clang++ cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_DEBUG="-O1 -g1 -DNDEBUG" \
  -DMAGCAL_SANITIZE=ON -DCMAKE_UNITY_BUILD=ON -DMAGCAL_BUILD_EVAL=OFF >/dev/null
cmake --build build-asan -j"$jobs"
step "ASan + UBSan tests (ctest in build-asan/)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs" -E 'python|consumer|valgrind|pkgconfig'

# Valgrind runs one test binary at a time and the determinism check one CLI
# at a time after its build, so each leaves a core idle: they run side by
# side, Valgrind's output held in a log and printed when it ends.
step "Valgrind on the C API tests, beside the determinism check: byte-identical JSON across runs and -O0/-O3 (build-det-O0/ against build-ci/)"
valgrind_log=$(mktemp)
bash scripts/valgrind.sh build-ci >"$valgrind_log" 2>&1 &
valgrind_pid=$!
trap 'kill "$valgrind_pid" 2>/dev/null || true' EXIT  # the determinism check failed first
MAGCAL_JOBS=$jobs MAGCAL_DET_O3_DIR=build-ci bash scripts/determinism.sh
valgrind_rc=0
wait "$valgrind_pid" || valgrind_rc=$?
trap - EXIT
cat "$valgrind_log"
rm -f "$valgrind_log"
[ "$valgrind_rc" -eq 0 ] || { echo "test-all: Valgrind failed (exit $valgrind_rc)" >&2; exit "$valgrind_rc"; }

step "WebAssembly build and JS tests"
bash scripts/test-js.sh

if [ -f scripts/test-browser.sh ]; then
  step "browser test (headless Chromium, mocked Web Serial)"
  bash scripts/test-browser.sh
fi

end_step
printf '\n==== elapsed per step\n'
printf '%s\n' "${times[@]}"
printf '%4d s  total\n' "$SECONDS"
printf '\n==== all tests passed\n'
