#!/usr/bin/env bash
# ThreadSanitizer on the calibration's worker threads (core/src/util/parallel.cpp)
# and on magcal batch's pool of units (cli/batch.cpp): builds the core, the
# thread tests and the CLI with -fsanitize=thread in build-tsan/ and runs them. Not part of scripts/test-all.sh (it adds a full build of the
# core, about 4 minutes on 2 cores); run it after changing parallel code.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${MAGCAL_TSAN_BUILD_DIR:-$root/build-tsan}
flags="-fsanitize=thread -O1 -g"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread -DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=thread \
  -DMAGCAL_BUILD_EXAMPLES=OFF >/dev/null
cmake --build "$build" --target test_threads test_calibration test_parser test_capi magcal_cli -j"$(nproc)"
for t in test_threads test_calibration test_parser capi/test_capi; do  # test_capi: magcal_calibrate_many's pool
  TSAN_OPTIONS=halt_on_error=1 "$build/tests/$t"
done
# magcal batch's pool of units (cli/batch.cpp): workers, the ordered writer,
# the resume record and the database, on two jobs, then a rerun that skips.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for i in $(seq 1 24); do "$build/bin/magcal" simulate --seed "$i" --samples 90 --out "$work/u$i.csv"; done
echo "not a capture" >"$work/bad.csv"
for pass in first rerun; do
  rc=0
  TSAN_OPTIONS=halt_on_error=1:exitcode=66 "$build/bin/magcal" batch "$work" --jobs 2 --out-dir "$work/cal" \
    --summary "$work/s.csv" --db "$work/d.sqlite" >/dev/null 2>&1 || rc=$?
  [ "$rc" = 3 ] || { echo "tsan: magcal batch ($pass) exited $rc (66: a data race)" >&2; exit 1; }
done
echo "tsan: no data race reported"
