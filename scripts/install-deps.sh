#!/usr/bin/env bash
# Installs everything mawpf needs to build and test, from Debian's packages only.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
  build-essential cmake libcli11-dev libgtest-dev libbenchmark-dev python3 \
  python3-matplotlib parallel >/dev/null
# The plan viewer: nlohmann-json for the exports; Chromium, Node.js (>= 20)
# and npm for its browser test. A machine that has Node.js already keeps it.
VIEWER_PKGS="nlohmann-json3-dev chromium fonts-dejavu-core"
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then VIEWER_PKGS="$VIEWER_PKGS nodejs npm"; fi
$SUDO apt-get install -y -qq --no-install-recommends $VIEWER_PKGS >/dev/null
echo "install-deps: done"
