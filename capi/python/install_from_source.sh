#!/usr/bin/env bash
# The README's Python install, as a user runs it: a fresh venv (Debian's
# python3 with --system-site-packages, for NumPy), then from the repository
# root `pip install ./capi/python` (offline: --no-index proves nothing is
# fetched; pip's build isolation stays on), which builds libmagcal with CMake
# into BUILD_DIR and packages it; then the tests against the installed copy.
#   capi/python/install_from_source.sh BUILD_DIR
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:?usage: install_from_source.sh BUILD_DIR}
py=${MAGCAL_PYTHON:-/usr/bin/python3}
export MAGCAL_TEST_DATA=${MAGCAL_TEST_DATA:-$root/tests/data}
work=$(mktemp -d /tmp/magcal-pysrc.XXXXXX)
trap 'rm -rf "$work"' EXIT
"$py" -m venv --system-site-packages "$work/venv"
start=$(date +%s)
(cd "$root" && MAGCAL_BUILD_DIR="$build" "$work/venv/bin/pip" install --no-index ./capi/python >"$work/pip.log" 2>&1) \
  || { cat "$work/pip.log" >&2; exit 1; }
echo "python: pip install ./capi/python took $(( $(date +%s) - start )) s: $(grep -o 'Successfully installed.*' "$work/pip.log")"
cd "$work" && "$work/venv/bin/python" -c 'import magcal, os; print("python: magcal", magcal.version(), "from", os.path.dirname(magcal.__file__))'
# The README's Python snippet, as written there, from the repository root.
"$work/venv/bin/python" - "$root/README.md" >"$work/readme.py" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
print(re.search(r"\*\*Python\*\*.*?```python\n(.*?)```", text, re.S).group(1))
PY
(cd "$root" && "$work/venv/bin/python" "$work/readme.py") || { echo "python: the README's snippet failed" >&2; exit 1; }
echo "python: the README's snippet ran"
"$work/venv/bin/python" -m pytest -q -rs "$here/tests" -p no:cacheprovider
