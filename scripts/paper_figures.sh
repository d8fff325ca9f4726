#!/usr/bin/env bash
# Regenerates the committed figures and tables of docs/results.md ("The paper's experiments")
# from the committed results files alone (no solver runs):
#   docs/data/paper.jsonl    -> docs/figures/paper/    per-map grid, cactus, summary table
#   docs/data/heatmap.jsonl  -> docs/figures/heatmap/  LaCAM L=6 over Vmax x Trot, forbid/allow
#   docs/data/ablation.jsonl -> docs/figures/ablation/ all / -division sort / -pruning
#   docs/data/tables.jsonl   -> docs/figures/tables/   classic vs multi-step PIBT, macro vs rolling
# One folder per suite, so that a run shared by two suites (the heatmap's Vmax=Trot=2 cell is also a
# point of the paper's figure) is counted with its own suite's seeds only.
# Needs Debian's python3-matplotlib (plot.py re-executes itself with /usr/bin/python3).
set -euo pipefail
cd "$(dirname "$0")/.."
for suite in paper heatmap ablation tables; do
  python3 scripts/plot.py "docs/data/$suite.jsonl" --out "docs/figures/$suite" \
    --suite "bench/suites/$suite.toml"
done
