#!/usr/bin/env bash
# The inner loop (docs/testing.md): an incremental Release build in build/
# (or $MAGCAL_BUILD), the ctest suites labelled unit, and the JS tests that
# need no browser, serial port or bundler, against the last wasm build in
# js/dist/ (bash scripts/build-wasm.sh makes it; skipped with a message
# when absent). Installs nothing: run scripts/setup.sh --full once first.
# Usage: bash scripts/check.sh [ctest -R regex]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${MAGCAL_BUILD:-build}
jobs=$(nproc)
[ -f "$build/CMakeCache.txt" ] || cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$jobs"
ctest --test-dir "$build" -L unit -j"$jobs" --output-on-failure ${1:+-R "$1"}
if [ -f js/dist/magcal_wasm.mjs ] && [ -d js/node_modules ]; then
  # Not here: bundlers, pack, browser (builds and Chromium), the serial and
  # device suites (socat, serialport), examples-rig, memory-cap (slow).
  cd js
  find test -maxdepth 1 -name "*.test.mjs" \
    ! -name bundlers.test.mjs ! -name pack.test.mjs ! -name browser.test.mjs ! -name cli-capture.test.mjs \
    ! -name device-send.test.mjs ! -name examples-rig.test.mjs ! -name memory-cap.test.mjs | sort |
    MAGCAL_NATIVE_CLI=$PWD/../$build/bin/magcal xargs node --test --test-reporter=dot
else
  echo "check: js/dist or js/node_modules is absent: the JS tests were not run (bash scripts/build-wasm.sh)"
fi
echo "check: ok"
