#!/usr/bin/env bash
# Same seeds, same plans: runs a fixed set of small instances (several maps,
# all four solvers, both follower modes, a few seeds, two models) with two
# mawpf binaries and compares the result files without their timing lines
# (comp_time, *_ms, the times of lns2's collisions_over_time).
#
#   scripts/compare_plans.sh BASE_BINARY NEW_BINARY [WORK_DIR]
#
# Scenarios are generated once with BASE_BINARY (and NEW_BINARY's `gen` is
# checked to write the same files). Exit 0 when every result matches.
set -euo pipefail
base=${1:?base binary}
new=${2:?new binary}
work=${3:-$(mktemp -d /tmp/mawpf-compare.XXXXXX)}
maps=${MAWPF_MAPS:-$(cd "$(dirname "$0")/../../shared/maps" 2>/dev/null && pwd || echo /work/shared/maps)}
mkdir -p "$work/scen" "$work/base" "$work/new"

# map:agents -- small enough that every solver finishes in about a second.
instances=(empty-32-32:24 random-32-32-20:20 room-32-32-4:16 maze-32-32-4:8 warehouse-10-20-10-2-1:5)
solvers=(pp pibt lacam lns2)
followers=(forbid allow)
seeds=(1 2 3)
models=("--vmax 2 --trot 2" "--vmax 3 --trot 1")

# Drops the lines that depend on wall-clock time; keeps the counts of
# collisions_over_time ("ms:pairs;..." -> "pairs;...").
normalise() {
  grep -v -E '^(comp_time|read_time|first_solution_ms|[a-z_]*_ms)=' "$1" |
    sed -E '/^collisions_over_time=/{s/[0-9]+:([0-9]+)/\1/g}'
}

total=0 same=0
for inst in "${instances[@]}"; do
  map=${inst%%:*} n=${inst##*:}
  for seed in "${seeds[@]}"; do
    scen="$work/scen/$map-$seed.scen"
    "$base" gen -m "$maps/$map.map" -N "$n" --seed "$seed" -o "$scen" >/dev/null
    "$new" gen -m "$maps/$map.map" -N "$n" --seed "$seed" -o "$scen.new" >/dev/null
    cmp -s "$scen" "$scen.new" || echo "DIFF gen $map seed $seed"
    for model in "${models[@]}"; do
      mtag=$(echo "$model" | tr -d ' -' )
      for solver in "${solvers[@]}"; do
        for follower in "${followers[@]}"; do
          tag="$map-$seed-$mtag-$solver-$follower"
          args=(solve -m "$maps/$map.map" -i "$scen" -N "$n" --solver "$solver" --seed "$seed"
                --follower "$follower" $model -t 20)
          "$base" "${args[@]}" -o "$work/base/$tag.txt" >/dev/null 2>&1 || true
          "$new" "${args[@]}" -o "$work/new/$tag.txt" >/dev/null 2>&1 || true
          total=$((total + 1))
          if diff -q <(normalise "$work/base/$tag.txt") <(normalise "$work/new/$tag.txt") >/dev/null; then
            same=$((same + 1))
          else
            echo "DIFF $tag (status base=$(grep '^status=' "$work/base/$tag.txt" | cut -d= -f2)" \
                 "new=$(grep '^status=' "$work/new/$tag.txt" | cut -d= -f2))"
          fi
        done
      done
    done
  done
done
echo "compare_plans: $same of $total result files identical (without timing lines); files in $work"
[ "$same" -eq "$total" ]
