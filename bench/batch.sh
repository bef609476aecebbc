#!/usr/bin/env bash
# magcal batch against one `magcal calibrate` process per unit, on two sets
# of simulated units written to files: 1,000 small units (8 x 360 samples)
# and 100 large ones (8 x 100,000 samples, 11 MB each, 1.1 GB in all), with
# --jobs 1 and --jobs 2; and the peak resident memory (/usr/bin/time -v) of
# a batch of many units against a batch of one, per job count. Prints the
# load average before and after: on a shared machine compare figures only
# within one run (and the kernel's autogroup scheduling gives a terminal's
# processes one share of the machine, however many threads they run: on a
# busy machine --jobs 2 cannot show its wall-clock gain; the CPU column does
# not depend on the load). The figures in docs/performance.md ("Batch")
# come from it.
#
# Env: MAGCAL_BENCH_BUILD_DIR (default build; the CLI is built there in
# Release), MAGCAL_BENCH_TMP (where the units are written; default a fresh
# folder under /tmp, removed at the end), MAGCAL_BENCH_RUNS (timed runs per
# row, default 3), MAGCAL_BENCH_QUICK=1 (100 small and 10 large units),
# MAGCAL_BENCH_NO_INSTALL=1 (do not install hyperfine and time).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${MAGCAL_BENCH_BUILD_DIR:-$root/build}
runs=${MAGCAL_BENCH_RUNS:-3}
n_small=1000 n_large=100
[ "${MAGCAL_BENCH_QUICK:-}" = 1 ] && n_small=100 n_large=10

if [ "${MAGCAL_BENCH_NO_INSTALL:-}" != 1 ]; then
  MAGCAL_EXTRA_PACKAGES="hyperfine time" bash "$root/scripts/setup.sh" --main
fi
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target magcal_cli -j2 >/dev/null
cli=$build/bin/magcal

tmp=${MAGCAL_BENCH_TMP:-$(mktemp -d)}
mkdir -p "$tmp"
[ -n "${MAGCAL_BENCH_TMP:-}" ] || trap 'rm -rf "$tmp"' EXIT

echo "bench/batch.sh: $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) (start)"
echo "magcal $("$cli" version | cut -d' ' -f2), $n_small small units (8 x 360), $n_large large units (8 x 100,000)"

simulate() {  # folder count samples
  mkdir -p "$1"
  local i
  for ((i = 1; i <= $2; i++)); do
    f=$(printf '%s/unit-%05d.csv' "$1" "$i")
    [ -s "$f" ] || "$cli" simulate --seed "$i" --samples "$3" --out "$f"
  done
}
simulate "$tmp/small" "$n_small" 360
simulate "$tmp/large" "$n_large" 100000
echo "units written: small $(du -sh "$tmp/small" | cut -f1), large $(du -sh "$tmp/large" | cut -f1)"

# One process per unit, as a shell loop around magcal calibrate would be.
cat >"$tmp/loop.sh" <<'LOOP'
#!/usr/bin/env bash
set -e
cli=$1 in=$2 out=$3
mkdir -p "$out"
for f in "$in"/*.csv; do u=${f##*/}; "$cli" calibrate "$f" --out "$out/${u%.csv}.json" >/dev/null; done
LOOP

mean_s() {  # name command...: mean wall time in seconds over $runs runs after one warm-up
  local name=$1; shift
  if command -v hyperfine >/dev/null; then
    hyperfine --style none --warmup 1 --runs "$runs" --export-json "$tmp/h.json" "$*" >/dev/null 2>&1
    python3 -c "import json,sys; r=json.load(open(sys.argv[1]))['results'][0]; print(f\"{r['mean']:.3f} {r['min']:.3f} {r['max']:.3f} {r['user'] + r['system']:.3f}\")" "$tmp/h.json"
  else
    "$@" >/dev/null 2>&1
    local t0 t1 sum=0 k
    for ((k = 0; k < runs; k++)); do
      t0=$(date +%s.%N); "$@" >/dev/null 2>&1; t1=$(date +%s.%N)
      sum=$(echo "$sum + $t1 - $t0" | bc -l)
    done
    printf '%.3f - - -\n' "$(echo "$sum / $runs" | bc -l)"
  fi
}

peak_kb() {  # command...: the peak resident set of the command, KiB
  /usr/bin/time -v "$@" 2>&1 >/dev/null | awk -F': ' '/Maximum resident set size/ {print $2}'
}

declare -A T
row() {  # key label command...
  local key=$1 label=$2; shift 2
  read -r mean lo hi cpu < <(mean_s "$label" "$@")
  T[$key]=$mean
  printf '| %s | %s | %s - %s | %s |\n' "$label" "$mean" "$lo" "$hi" "$cpu"
}

for set in small large; do
  n=$n_small; [ $set = large ] && n=$n_large
  echo
  echo "## $set units ($n), wall seconds (mean of $runs runs after a warm-up; min - max)"
  echo "| command | mean s | range s | CPU s (user + system) |"
  echo "|---|---|---|---|"
  row "$set.j1" "magcal batch --jobs 1" "$cli" batch "$tmp/$set" --out-dir "$tmp/out-$set" --force --jobs 1 --summary "$tmp/s-$set.csv"
  row "$set.j2" "magcal batch --jobs 2" "$cli" batch "$tmp/$set" --out-dir "$tmp/out-$set" --force --jobs 2 --summary "$tmp/s-$set.csv"
  row "$set.loop" "one magcal calibrate process per unit" bash "$tmp/loop.sh" "$cli" "$tmp/$set" "$tmp/loop-$set"
  row "$set.skip" "magcal batch --jobs 2, rerun (every unit skipped)" "$cli" batch "$tmp/$set" --out-dir "$tmp/out-$set" --jobs 2
  python3 - "${T[$set.j1]}" "${T[$set.j2]}" "${T[$set.loop]}" "$n" <<'PY'
import sys
j1, j2, loop, n = map(float, sys.argv[1:])
print(f"\n{n / j1:.0f} units/s with 1 job, {n / j2:.0f} with 2; jobs 2 / jobs 1: {j1 / j2:.2f}x (target >= 1.8x); "
      f"batch --jobs 2 / one process per unit: {loop / j2:.2f}x (target >= 3x for small units); "
      f"batch --jobs 1 / one process per unit: {loop / j1:.2f}x")
PY
done

echo
echo "## Peak resident memory (/usr/bin/time -v), KiB"
echo "| units | --jobs | all units | one unit per job | ratio (target <= 2) |"
echo "|---|---|---|---|---|"
for set in small large; do
  n=$n_small; [ $set = large ] && n=$n_large
  for j in 1 2; do
    # "One unit per job": a batch of j units on j jobs.
    mkdir -p "$tmp/one-$set-$j"
    for ((k = 1; k <= j; k++)); do cp "$(printf '%s/%s/unit-%05d.csv' "$tmp" $set $k)" "$tmp/one-$set-$j/"; done
    many=$(peak_kb "$cli" batch "$tmp/$set" --out-dir "$tmp/mem-$set" --force --jobs $j --summary "$tmp/m.csv")
    one=$(peak_kb "$cli" batch "$tmp/one-$set-$j" --out-dir "$tmp/mem-one-$set" --force --jobs $j --summary "$tmp/m1.csv")
    printf '| %s x %s | %s | %s | %s | %s |\n' "$n" "$set" "$j" "$many" "$one" "$(python3 -c "print(f'{$many / $one:.2f}')")"
  done
done
echo
echo "load average $(cut -d' ' -f1-3 /proc/loadavg) (end)"
