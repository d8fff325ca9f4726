#!/usr/bin/env bash
# The whole test suite: installs the dependencies (Debian packages), builds,
# and runs every GoogleTest test through CTest. `--sanitize` builds and runs
# the same suite under AddressSanitizer and UndefinedBehaviorSanitizer;
# `--tsan` the GoogleTest suite under ThreadSanitizer (without the browser
# and benchmark-harness tests, which time a release binary).
# `--fuzz` runs the default suite, then every libFuzzer harness for 30 s
# (scripts/fuzz.sh; skipped with a message when clang++ is missing). The
# default run does not fuzz.
# Benchmark maps are read from ../shared/maps (override with MAWPF_MAPS=DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
# Without the maps about a hundred tests would fail one by one: say it once.
maps="${MAWPF_MAPS:-$(pwd)/../shared/maps}"
if [ ! -f "$maps/random-64-64-20.map" ]; then
  echo "scripts/test.sh: no benchmark maps in $maps (random-64-64-20.map missing); set MAWPF_MAPS to the folder of the MovingAI maps" >&2
  exit 2
fi
bash scripts/install-deps.sh
if [ "${1:-}" = "--tsan" ]; then
  export BUILD_DIR=build-tsan
  bash scripts/build.sh -DMAWPF_TSAN=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMAWPF_BUILD_BENCH=OFF -DMAWPF_BUILD_PYTHON=OFF
  cd "$BUILD_DIR"
  # halt_on_error: a data race fails the test that ran into it.
  TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" ctest --output-on-failure -j "$(nproc)" --timeout 1200 \
    -E "viewer_browser|bench_harness"
  exit 0
elif [ "${1:-}" = "--sanitize" ]; then
  export BUILD_DIR=build-asan
  # The Python module is left out: an ASan-built extension needs libasan preloaded into python3.
  bash scripts/build.sh -DMAWPF_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMAWPF_BUILD_BENCH=OFF -DMAWPF_BUILD_PYTHON=OFF
else
  export BUILD_DIR=build
  bash scripts/build.sh
fi
cd "$BUILD_DIR"
ctest --output-on-failure -j "$(nproc)" --timeout 600
if [ "${1:-}" = "--fuzz" ]; then
  cd ..
  bash scripts/fuzz.sh 30
fi
