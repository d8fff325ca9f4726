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
# The Python module (python/): pybind11, numpy, pytest for its tests, and the
# venv/pip/setuptools/wheel of the offline `pip install --no-build-isolation .`.
$SUDO apt-get install -y -qq --no-install-recommends pybind11-dev python3-pybind11 python3-dev \
  python3-numpy python3-pytest python3-venv python3-pip python3-setuptools python3-wheel >/dev/null
echo "install-deps: done"
