#!/usr/bin/env bash
# Builds the magcal-roll wheel around a built libmagcal.so with the in-tree
# backend (pip's build isolation on, no index: nothing is downloaded),
# checks its tag and contents, builds the sdist and checks it carries the C++
# sources, installs the wheel into a fresh venv (Debian's python3,
# --system-site-packages for NumPy, pytest, pyserial, pandas, mypy) and runs
# the pytest suite against the installed copy.
#   capi/python/build_and_test.sh /path/to/libmagcal.so
# MAGCAL_CLI and MAGCAL_RECEIVER (ctest sets them) enable the tests that
# compare with the CLI and talk to the firmware receiver.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
lib=${1:?usage: build_and_test.sh LIBMAGCAL_SO}
[ -f "$lib" ] || { echo "build_and_test.sh: $lib: no such file" >&2; exit 1; }
lib=$(realpath "$lib")
py=${MAGCAL_PYTHON:-/usr/bin/python3}
work=$(mktemp -d /tmp/magcal-py.XXXXXX)
trap 'rm -rf "$work"' EXIT
cp -r "$here" "$work/src"
rm -rf "$work/src/build" "$work/src/dist"
(cd "$work/src" && MAGCAL_LIB="$lib" "$py" -m pip wheel --no-deps --no-index -w "$work/wheels" . >"$work/wheel.log" 2>&1) \
  || { cat "$work/wheel.log" >&2; exit 1; }
wheel=$(ls "$work"/wheels/*.whl)
name=$(basename "$wheel")
echo "python: built $name"
version=$("$py" -c 'import ctypes,sys; f=ctypes.CDLL(sys.argv[1]).magcal_version; f.restype=ctypes.c_char_p; print(f().decode())' "$lib")
case $name in
  magcal_roll-"$version"-py3-none-linux_*.whl) ;;
  *) echo "python: $name is not magcal_roll-$version-py3-none-linux_<arch>.whl" >&2; exit 1;;
esac
"$py" - "$wheel" <<'PY'
import sys, zipfile
names = set(zipfile.ZipFile(sys.argv[1]).namelist())
need = {"magcal/__init__.py", "magcal/py.typed", "magcal/libmagcal.so", "magcal/device.py"}
missing = need - names
if missing:
    sys.exit(f"python: the wheel lacks {sorted(missing)}")
meta = zipfile.ZipFile(sys.argv[1]).read([n for n in names if n.endswith("dist-info/METADATA")][0]).decode()
assert "Name: magcal-roll" in meta and "Requires-Dist: numpy" in meta and 'extra == "serial"' in meta, meta[:400]
print(f"python: wheel holds {len(names)} files, py.typed and libmagcal.so among them")
PY
# The sdist (the backend's hook, from the repository's copy) carries the C++ it builds from.
sdist=$(cd "$here" && "$py" -c 'import sys; sys.path.insert(0, "_build"); import magcal_build; print(magcal_build.build_sdist(sys.argv[1]))' "$work/sdist")
tar -tzf "$work/sdist/$sdist" > "$work/sdist.txt"
for f in native/CMakeLists.txt native/core/src/device/device_protocol.cpp native/core/include/magcal/device_protocol.hpp \
         native/capi/include/magcal.h native/capi/magcal.map pyproject.toml _build/magcal_build.py magcal/py.typed PKG-INFO; do
  grep -q "^magcal_roll-$version/$f\$" "$work/sdist.txt" || { echo "python: the sdist $sdist lacks $f" >&2; exit 1; }
done
echo "python: sdist $sdist carries $(grep -c '^magcal_roll-[^/]*/native/.*\.[ch]pp$' "$work/sdist.txt") C++ files"
# Its native/ is a complete CMake tree for the library (configure only: the
# compile is the one capi/python/install_from_source.sh measures).
if command -v cmake >/dev/null; then
  mkdir -p "$work/unpacked" && tar -xzf "$work/sdist/$sdist" -C "$work/unpacked"
  cmake -S "$work/unpacked/magcal_roll-$version/native" -B "$work/sdist-build" -DCMAKE_BUILD_TYPE=Release \
    -DMAGCAL_BUILD_TESTS=OFF -DMAGCAL_BUILD_CLI=OFF -DMAGCAL_BUILD_EXAMPLES=OFF -DMAGCAL_BUILD_EVAL=OFF \
    >"$work/sdist-cmake.log" 2>&1 || { cat "$work/sdist-cmake.log" >&2; echo "python: the sdist's native/ does not configure" >&2; exit 1; }
  grep -q "magcal_shared" "$work/sdist-build/capi/Makefile" 2>/dev/null || [ -f "$work/sdist-build/build.ninja" ] \
    || { echo "python: the sdist's CMake tree has no magcal_shared target" >&2; exit 1; }
  echo "python: the sdist's native/ configures with CMake"
fi
"$py" -m venv --system-site-packages "$work/venv"
"$work/venv/bin/pip" install --no-deps --no-index -q "$wheel"
# From outside the source tree, so `import magcal` is the installed wheel.
cd "$work" && "$work/venv/bin/python" -m pytest -q -rs -s "$here/tests" -p no:cacheprovider
