#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the default demo: 40 AGVs on the
# project's own small warehouse map (examples/warehouse-small.map), solved by
# LaCAM and checked by the validator. Needs no downloaded data.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
mkdir -p out
./build/mawpf gen -m examples/warehouse-small.map -N 40 --seed 1 -o out/demo.scen
./build/mawpf solve -m examples/warehouse-small.map -i out/demo.scen -N 40 -t 10 -o out/demo-result.txt -v 1
./build/mawpf validate -m examples/warehouse-small.map out/demo-result.txt -i out/demo.scen
