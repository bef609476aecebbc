#!/usr/bin/env bash
# Runs the C API test binaries of an existing (non-sanitizer) build under
# Valgrind memcheck; exits non-zero on any memory error or definite/indirect
# leak, or when a test fails.
# Usage: scripts/valgrind.sh BUILD_DIR     (e.g. build-ci, after cmake --build)
set -euo pipefail
build=${1:?usage: scripts/valgrind.sh BUILD_DIR}
[ -d "$build" ] || { echo "valgrind.sh: no build folder $build" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "valgrind.sh: valgrind is not installed (scripts/setup.sh --full)" >&2; exit 2; }
if grep -q '^MAGCAL_SANITIZE:BOOL=ON' "$build/CMakeCache.txt" 2>/dev/null; then
  echo "valgrind.sh: $build is an ASan build; Valgrind needs a plain one" >&2
  exit 2
fi

# The three the suite must have, then any other C API test binary (the bad-input table, ...).
required=(test_capi test_capi_parser test_capi_static)
bins=()
for t in "${required[@]}"; do
  f=$(find "$build" -type f -name "$t" -perm -u+x | head -n 1)
  [ -n "$f" ] || { echo "valgrind.sh: $t not found under $build (build it first)" >&2; exit 2; }
  bins+=("$f")
done
while IFS= read -r f; do
  case " ${bins[*]} " in *" $f "*) ;; *) bins+=("$f") ;; esac
done < <(find "$build" -type f -name 'test_capi_*' -perm -u+x ! -name '*.*' | sort)

# Each binary's arguments as ctest gives them (its first test's command
# line, from ctest --show-only=json-v1), so that a test added to
# tests/capi/CMakeLists.txt with arguments needs nothing here.
declare -A args_of
while IFS=$'\t' read -r name line; do
  [ -n "${args_of[$name]+set}" ] || args_of[$name]=$line
done < <(cd "$build" && ctest --show-only=json-v1 | python3 -c '
import json, os, shlex, sys
for t in json.load(sys.stdin)["tests"]:
    c = t.get("command") or []
    if c and os.path.basename(c[0]).startswith("test_capi"):
        print(os.path.basename(c[0]) + "\t" + shlex.join(c[1:]))
')

fail=0
for f in "${bins[@]}"; do
  log=$(mktemp)
  # The tests run from their folder, like ctest does.
  eval "args=(${args_of[$(basename "$f")]:-})"
  if (cd "$(dirname "$f")" && valgrind --error-exitcode=1 --leak-check=full \
        --errors-for-leak-kinds=definite,indirect --track-origins=yes -q "./$(basename "$f")" ${args[@]+"${args[@]}"}) >"$log" 2>&1; then
    echo "valgrind: $(basename "$f"): clean ($(tail -n 1 "$log"))"
  else
    echo "valgrind: $(basename "$f"): FAILED" >&2
    cat "$log" >&2
    fail=1
  fi
  rm -f "$log"
done
exit $fail
