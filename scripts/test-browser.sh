#!/usr/bin/env bash
# Browser tests of the page (js/app): Debian's Chromium driven by playwright-core
# (from npm, never downloading a browser) against the page served on 127.0.0.1:
# capture.test.mjs (the serial capture, then app.test.mjs: one test per page
# defect found, and responsive.test.mjs: the long-task limit of 100 ms),
# device.test.mjs (the app installed from the packed package, the C receiver
# behind a fake port), bench.test.mjs (the page at the rig bench) and its second part
# (certificate, layout, storage, correction, labels), and session-size.test.mjs
# (8 x 400,000 samples stored and restored). Exits non-zero on failure;
# screenshots go to tests/browser/out/. Where the long tasks go:
# node tests/browser/profile-longtasks.mjs [LIMIT_MS].
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"

chromium="${CHROMIUM:-/usr/bin/chromium}"
if [ ! -x "$chromium" ]; then
  echo "test-browser: $chromium missing; installing Debian's chromium" >&2
  MAGCAL_EXTRA_PACKAGES=chromium bash scripts/setup.sh --main
fi
command -v node >/dev/null || { echo "test-browser: Node.js 20 is needed" >&2; exit 1; }

# The page loads the wasm build; build it once if it is not there.
if [ ! -f js/dist/magcal_wasm.wasm ] || [ ! -f js/dist/magcal_wasm.mjs ]; then
  bash scripts/build-wasm.sh
fi

# playwright-core only: it ships no browser and downloads none.
export PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1
if [ ! -d tests/browser/node_modules/playwright-core ]; then
  (cd tests/browser && npm ci --no-audit --no-fund --loglevel=error)
fi

cd tests/browser
CHROMIUM="$chromium" node --test capture.test.mjs
# The app as installed from the packed package: live check, Send to device, offline.
CHROMIUM="$chromium" node --test device.test.mjs
# The page at the rig bench: header-less devices, baud rate, device formats, caps.
CHROMIUM="$chromium" node --test bench.test.mjs
# The rig bench, second part: the certificate, figure layout and units,
# storage, the live check's roll correction, labels by the core's rule.
for f in certificate layout storage correction labels; do
  CHROMIUM="$chromium" node --test "$f.test.mjs"
done
# Export batch summary: the page's session in the columns of magcal batch --summary.
CHROMIUM="$chromium" node --test batch-summary.test.mjs
# A session of 8 x 400,000 samples through a reload, a second tab and a closed tab (binary IndexedDB form).
CHROMIUM="$chromium" node --test session-size.test.mjs
echo "test-browser: screenshots in tests/browser/out/"
