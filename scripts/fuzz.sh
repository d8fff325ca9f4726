#!/usr/bin/env bash
# Builds the libFuzzer harnesses (fuzz/, clang with ASan+UBSan) into
# build-fuzz/ (or $FUZZ_BUILD_DIR), writes the seed corpus
# (scripts/fuzz_corpus.py) and runs each harness for SECONDS (default 30),
# niced. Finds (crashes, sanitizer reports, timeouts) are written to
# build-fuzz/findings/HARNESS/ and make the script exit 1. Without clang++ it
# prints a message and exits 0 (scripts/test.sh --fuzz, CI).
#
# usage: scripts/fuzz.sh [SECONDS] [HARNESS...]   (harnesses: fuzz_map fuzz_scenario fuzz_result fuzz_tasks fuzz_cli)
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-30}
shift || true
HARNESSES=("$@")
[ ${#HARNESSES[@]} -eq 0 ] && HARNESSES=(fuzz_map fuzz_scenario fuzz_result fuzz_tasks fuzz_cli)
if ! command -v clang++ >/dev/null 2>&1; then
  echo "fuzz: clang++ not found, fuzzing skipped (apt-get install clang)"
  exit 0
fi
# Absolute: the CLI harness changes its working folder, libFuzzer writes the corpus later.
DIR=$(realpath -m "${FUZZ_BUILD_DIR:-build-fuzz}")
CXX=clang++ cmake -S . -B "$DIR" -DMAWPF_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMAWPF_BUILD_TESTS=OFF \
  -DMAWPF_BUILD_BENCH=OFF >/dev/null
cmake --build "$DIR" -j "$(nproc)" --target mawpf "${HARNESSES[@]}"
python3 scripts/fuzz_corpus.py "$DIR/seeds" --mawpf "$DIR/mawpf"
status=0
for h in "${HARNESSES[@]}"; do
  mkdir -p "$DIR/corpus/$h" "$DIR/findings/$h"
  echo "fuzz: $h for ${SECONDS_EACH}s"
  # -timeout: one input taking over 10 s is a find (a hang); -rss_limit_mb: so is a runaway allocation.
  if ! nice "$DIR/$h" "$DIR/corpus/$h" "$DIR/seeds/$h" -max_total_time="$SECONDS_EACH" -max_len=4096 \
      -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$DIR/findings/$h/" \
      >"$DIR/findings/$h.log" 2>&1; then
    echo "fuzz: $h FOUND a fault, see $DIR/findings/$h/ and $DIR/findings/$h.log"
    status=1
  fi
  grep -E "stat::number_of_executed_units|Done [0-9]+ runs" "$DIR/findings/$h.log" | tail -2 || true
done
exit $status
