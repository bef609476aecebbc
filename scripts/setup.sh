#!/usr/bin/env bash
# Installs what the build and the tests need, from Debian's archive only.
# Idempotent: packages already present are skipped, so a warm machine pays nothing.
set -euo pipefail
# libssl-dev and libsqlite3-dev: magcal batch (SHA-256 of inputs, the SQLite record).
want=(build-essential cmake libeigen3-dev doctest-dev nlohmann-json3-dev libfast-float-dev python3 libssl-dev libsqlite3-dev)
case "${1:-}" in
  --full) want+=(emscripten chromium valgrind clang libclang-rt-14-dev libbenchmark-dev socat pkg-config locales python3-numpy python3-venv python3-pytest python3-serial python3-mypy python3-pandas) ;;
  --main) ;;
esac
[ -n "${MAGCAL_EXTRA_PACKAGES:-}" ] && want+=(${MAGCAL_EXTRA_PACKAGES})
missing=()
for p in "${want[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The C API locale test needs a comma-decimal locale (de_DE.UTF-8).
if [ "${1:-}" = "--full" ] && ! locale -a 2>/dev/null | grep -qi '^de_DE\.utf8$'; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO sed -i 's/^# *de_DE.UTF-8 UTF-8/de_DE.UTF-8 UTF-8/' /etc/locale.gen
  grep -q '^de_DE.UTF-8 UTF-8' /etc/locale.gen || echo 'de_DE.UTF-8 UTF-8' | $SUDO tee -a /etc/locale.gen >/dev/null
  $SUDO locale-gen >/dev/null
fi
