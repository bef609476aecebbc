#!/usr/bin/env bash
# The inner loop (docs/testing.md): an incremental Release build in build/
# (or $MAGCAL_BUILD), the ctest suites labelled unit, and the JS tests that
# need no browser, serial port or bundler, against the last wasm build in
# js/dist/ (bash scripts/build-wasm.sh makes it; skipped with a message when
# absent). Installs nothing: run scripts/setup.sh --full once first.
#
# The JS tests run when a file under js/ (js/dist included: a new wasm
# build) changed since they last passed here, or with --js; --no-js skips
# them. A C++ change alone does not run them: they test js/dist, which only
# build-wasm.sh changes.
# Usage: bash scripts/check.sh [--js | --no-js] [ctest -R regex]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${MAGCAL_BUILD:-build}
jobs=$(nproc)
js=auto
case "${1:-}" in
  --js) js=always; shift ;;
  --no-js) js=never; shift ;;
esac
[ -f "$build/CMakeCache.txt" ] || cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$jobs"
ctest --test-dir "$build" -L unit -j"$jobs" --output-on-failure ${1:+-R "$1"}

stamp="$build/check-js.passed"
if [ "$js" = auto ] && [ -f "$stamp" ] &&
   [ -z "$(find js -path js/node_modules -prune -o -newer "$stamp" -type f -print -quit)" ]; then
  js=never
  echo "check: nothing under js/ changed since the JS tests last passed: not run (--js runs them)"
fi
if [ "$js" = never ]; then
  :
elif [ -f js/dist/magcal_wasm.mjs ] && [ -d js/node_modules ]; then
  # Not here: bundlers, pack, browser (builds and Chromium), the serial and
  # device suites (socat, serialport), examples-rig, memory-cap (slow).
  # One file per core at a time: Node's default is one fewer than the cores,
  # a single file on this 2-core machine.
  (cd js
  find test -maxdepth 1 -name "*.test.mjs" \
    ! -name bundlers.test.mjs ! -name pack.test.mjs ! -name browser.test.mjs ! -name cli-capture.test.mjs \
    ! -name device-send.test.mjs ! -name examples-rig.test.mjs ! -name memory-cap.test.mjs | sort |
    MAGCAL_NATIVE_CLI=$PWD/../$build/bin/magcal xargs node --test --test-concurrency="$jobs" --test-reporter=dot)
  touch "$stamp"
else
  echo "check: js/dist or js/node_modules is absent: the JS tests were not run (bash scripts/build-wasm.sh)"
fi
echo "check: ok"
