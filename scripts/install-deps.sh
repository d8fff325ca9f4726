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
echo "install-deps: done"
