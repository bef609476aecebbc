#!/usr/bin/env bash
# The main job: install what is missing, build, calibrate the bundled example
# capture (8 azimuths, one roll turn each) and print the report.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --main
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target magcal_cli >/dev/null
mkdir -p out
echo "== magcal calibrate examples/data/capture.csv (default method: joint fit)"
./build/bin/magcal calibrate examples/data/capture.csv --out out/calibration.json
echo
echo "== the document's method on the same capture (MSE centre translation, least squares)"
./build/bin/magcal calibrate examples/data/capture.csv --document --out out/calibration-document.json | head -n 12
echo
echo "calibration written to out/calibration.json (document's method: out/calibration-document.json)"
