#!/bin/sh
# The browser test of the live view (view.test.mjs), as ctest's browser_view runs it:
#   tests/browser/run.sh WORK_DIR VSONAR_CLI
# installs playwright-core (package-lock.json, from the npm registry; no browser
# download) into WORK_DIR once, then drives Debian's Chromium. Screenshots land
# in WORK_DIR/out.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
work=$1
cli=$(cd "$(dirname "$2")" && pwd)/$(basename "$2")
mkdir -p "$work/out"
cp "$here/package.json" "$here/package-lock.json" "$here/view.test.mjs" "$work/"
if ! cmp -s "$here/package-lock.json" "$work/node_modules/.vsonar-lock" 2>/dev/null; then
  echo "browser test: npm ci (playwright-core) in $work"
  (cd "$work" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error)
  cp "$here/package-lock.json" "$work/node_modules/.vsonar-lock"
fi
[ -x "${CHROMIUM:-/usr/bin/chromium}" ] || { echo "browser test: no Chromium at ${CHROMIUM:-/usr/bin/chromium} (make deps)" >&2; exit 1; }
cd "$work"
VSONAR_CLI=$cli VSONAR_SOURCE_DIR=$(cd "$here/../.." && pwd) OUT_DIR="$work/out" exec node view.test.mjs
