#!/usr/bin/env bash
# Builds the wasm package and runs the JS checks: npm ci (when node_modules is
# missing or older than the lock file), build-wasm, tsc --noEmit --strict,
# node --test. Set MAGCAL_NATIVE_CLI to the native magcal binary to also run
# the parity test against it live.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
js=$root/js

if [ ! -d "$js/node_modules" ] || [ "$js/package-lock.json" -nt "$js/node_modules/.package-lock.json" ]; then
  (cd "$js" && npm ci --no-audit --no-fund)
fi
bash "$root/scripts/build-wasm.sh"
# Every tsconfig of the package: the main declarations and any sub-package's.
for cfg in "$js/tsconfig.json" "$js"/test/*/tsconfig.json; do
  [ -f "$cfg" ] || continue
  (cd "$js" && npx tsc --noEmit --strict -p "$cfg")
  echo "test-js: tsc --noEmit --strict -p ${cfg#"$js"/}: ok"
done
if [ -z "${MAGCAL_NATIVE_CLI:-}" ]; then
  for c in "$root/build-ci/bin/magcal" "$root/build/bin/magcal"; do
    [ -x "$c" ] && { export MAGCAL_NATIVE_CLI=$c; break; }
  done
fi
cd "$js" && find test -name "*.test.mjs" | sort | xargs node --test
