#!/usr/bin/env bash
# CTest entry of the viewer's browser test: run.sh MAWPF_BINARY WORK_DIR.
# Installs the pinned npm packages (package-lock.json) into WORK_DIR (the
# build dir, never the source tree) with `npm ci`, once per lockfile, then
# runs viewer_test.mjs with Debian's /usr/bin/chromium.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
binary=$1
work=$2
major=$(node -p 'process.versions.node.split(".")[0]')
if [ "$major" -lt 20 ]; then
  echo "viewer test: playwright-core needs Node.js >= 20, this is $(node --version)" >&2
  exit 1
fi
mkdir -p "$work"
if ! cmp -s "$here/package-lock.json" "$work/package-lock.json" || [ ! -d "$work/node_modules/playwright-core" ]; then
  cp "$here/package.json" "$here/package-lock.json" "$work/"
  (cd "$work" && npm ci --no-audit --no-fund --loglevel=error)
fi
exec node "$here/viewer_test.mjs" "$binary" "$work"
