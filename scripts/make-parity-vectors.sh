#!/usr/bin/env bash
# Regenerates the shared parity vectors in tests/data/ with the NATIVE CLI:
# a few small simulated captures and, for each case, the native calibration
# JSON. js/test/parity.test.mjs compares the JS package against them.
# Usage: scripts/make-parity-vectors.sh [path/to/native/magcal]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cli=${1:-${MAGCAL_NATIVE_CLI:-$root/build/bin/magcal}}
[ -x "$cli" ] || { echo "make-parity-vectors: native CLI not found at $cli" >&2; exit 1; }
out=$root/tests/data
mkdir -p "$out"

# Captures: name|simulate options. Small on purpose (< 200 KB in all).
captures=(
  "eight|--seed 11"
  "drift|--seed 12 --turns 2 --samples 180 --drift 5 --outliers 0.01"
  "four|--seed 13 --azimuths 0,90,180,270 --samples 200 --noise 2 --quantisation 0"
)
# Cases: name|capture|calibrate options.
cases=(
  "eight-default|eight|"
  "eight-document|eight|--document"
  "eight-mse-lsq|eight|--method mse --fit lsq"
  "eight-traditional-direct|eight|--method traditional --fit direct --k-form document"
  "eight-taubin-harmonic|eight|--fit taubin --bias harmonic --radius unit"
  "drift-default|drift|"
  "drift-mse-geometric|drift|--method mse --fit geometric --radius 1000"
  "four-default|four|"
  "four-lsq-origin|four|--method traditional --fit lsq_origin --no-outliers --no-saturation"
)

for c in "${captures[@]}"; do
  name=${c%%|*} opts=${c#*|}
  # shellcheck disable=SC2086
  "$cli" simulate $opts --out "$out/$name.csv"
done
manifest=$out/parity.json
{
  echo '{"generated_by": "scripts/make-parity-vectors.sh", "cases": ['
  sep=""
  for c in "${cases[@]}"; do
    IFS='|' read -r name cap opts <<<"$c"
    # shellcheck disable=SC2086
    "$cli" calibrate "$out/$cap.csv" $opts --json >"$out/$name.native.json"
    args=$(printf '%s\n' $opts | sed '/^$/d;s/.*/"&"/' | paste -sd, -)
    printf '%s  {"name": "%s", "csv": "%s.csv", "args": [%s], "native": "%s.native.json"}' "$sep" "$name" "$cap" "$args" "$name"
    sep=$',\n'
  done
  printf '\n]}\n'
} >"$manifest"
du -ch "$out"/*.csv "$out"/*.json | tail -1
