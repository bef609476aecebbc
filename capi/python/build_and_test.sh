#!/usr/bin/env bash
# Builds the magcal wheel around a built libmagcal.so, installs it into a fresh
# venv (Debian's python3, --system-site-packages for NumPy and pytest, no
# index) and runs the pytest suite against the installed copy.
#   capi/python/build_and_test.sh /path/to/libmagcal.so
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
lib=${1:?usage: build_and_test.sh LIBMAGCAL_SO}
# Absolute: the wheel is built in a copy of the package elsewhere.
[ -f "$lib" ] || { echo "build_and_test.sh: $lib: no such file" >&2; exit 1; }
lib=$(realpath "$lib")
py=${MAGCAL_PYTHON:-/usr/bin/python3}
work=$(mktemp -d /tmp/magcal-py.XXXXXX)
trap 'rm -rf "$work"' EXIT
cp -r "$here" "$work/src"
rm -rf "$work/src/build" "$work/src/dist" "$work/src"/*.egg-info
(cd "$work/src" && MAGCAL_LIB="$lib" "$py" -m pip wheel --no-deps --no-build-isolation --no-index -w "$work/wheels" . >"$work/wheel.log" 2>&1) \
  || { cat "$work/wheel.log" >&2; exit 1; }
wheel=$(ls "$work"/wheels/magcal-*.whl)
echo "python: built $(basename "$wheel")"
case $(basename "$wheel") in *none-any*) echo "python: the wheel has no platform tag" >&2; exit 1;; esac
"$py" -m venv --system-site-packages "$work/venv"
"$work/venv/bin/pip" install --no-deps --no-index -q "$wheel"
# From outside the source tree, so `import magcal` is the installed wheel.
cd "$work" && "$work/venv/bin/python" -m pytest -q -s "$here/tests" -p no:cacheprovider
