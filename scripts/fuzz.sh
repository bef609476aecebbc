#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan+UBSan) and runs each for
# SECONDS (default 60) on a working copy of its seed corpus in fuzz/corpus.
# Usage: scripts/fuzz.sh [SECONDS] [target ...]
#   (targets: parser calibrate json csv tracker apply receiver cli; default all)
# Every input that crashes, leaks or runs past FUZZ_TIMEOUT seconds (default
# 25) is left in build-fuzz/artifacts-TARGET/; copy each distinct one into
# fuzz/regressions/TARGET/ so that ctest replays it (fuzz_regress.TARGET).
# Reproduce one with: ./build-fuzz/fuzz/fuzz_TARGET FILE
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --full
secs=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(parser calibrate json csv tracker apply receiver cli)
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMAGCAL_BUILD_FUZZ=ON \
  -DMAGCAL_BUILD_TESTS=OFF -DMAGCAL_BUILD_CLI=OFF -DMAGCAL_BUILD_EXAMPLES=OFF >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target $(printf 'fuzz_%s ' "${targets[@]}")
status=0
for t in "${targets[@]}"; do
  work=build-fuzz/corpus-$t
  mkdir -p "$work" build-fuzz/artifacts-$t
  cp -n fuzz/corpus/$t/* "$work"/ 2>/dev/null || true
  extra=()
  [ "$t" = cli ] && extra+=(-close_fd_mask=2)  # the CLI's own messages on stderr
  echo "== fuzz_$t for ${secs}s"
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    ./build-fuzz/fuzz/fuzz_$t "$work" -max_total_time="$secs" -rss_limit_mb=2048 -max_len=65536 \
    -timeout="${FUZZ_TIMEOUT:-25}" -artifact_prefix=build-fuzz/artifacts-$t/ -print_final_stats=1 "${extra[@]}" 2>&1 |
    grep -aE 'stat::|Done|ERROR|SUMMARY|invariant violated|#[0-9]+[[:space:]]+(DONE|INITED)|^    #[0-4] ' || true
  if [ -n "$(find build-fuzz/artifacts-$t -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*')" ]; then
    echo "fuzz_$t found a problem: see build-fuzz/artifacts-$t/" >&2
    status=1
  fi
done
exit $status
