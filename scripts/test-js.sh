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
# Every file under test/, in two runs: the files scripts/check.sh runs, one
# per core at a time (Node's default is one fewer than the cores: a single
# file on a 2-core machine); then, one at a time, those it leaves out (they
# pack and bundle the package, drive Chromium, or talk over ptys and serial
# ports with timeouts) and test/capture/.
cd "$js"
serial='^test/(bundlers|pack|browser|cli-capture|device-send|examples-rig|memory-cap)\.test\.mjs$|^test/capture/'
all=$(find test -name "*.test.mjs" | sort)
grep -Ev "$serial" <<<"$all" | xargs node --test --test-concurrency="$(nproc)"
grep -E "$serial" <<<"$all" | xargs node --test
