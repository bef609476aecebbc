#!/usr/bin/env bash
# ThreadSanitizer on the calibration's worker threads (core/src/parallel.cpp):
# builds the core and the thread tests with -fsanitize=thread in build-tsan/
# and runs them. Not part of scripts/test-all.sh (it adds a full build of the
# core, about 4 minutes on 2 cores); run it after changing parallel code.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${MAGCAL_TSAN_BUILD_DIR:-$root/build-tsan}
flags="-fsanitize=thread -O1 -g"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread -DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=thread \
  -DMAGCAL_BUILD_EXAMPLES=OFF >/dev/null
cmake --build "$build" --target test_threads test_calibration test_parser -j"$(nproc)"
for t in test_threads test_calibration test_parser; do
  TSAN_OPTIONS=halt_on_error=1 "$build/tests/$t"
done
echo "tsan: no data race reported"
