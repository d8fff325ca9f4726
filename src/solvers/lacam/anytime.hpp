#pragma once
// Anytime LaCAM (--anytime): after the first solution, until the deadline or
// LacamParams::anytime_iterations rounds, improve SoC with two mechanisms:
//  - LaCAM* (lacam_star.hpp): the high-level search goes on with g-values,
//    rewiring and pruning against the best SoC known;
//  - refinement (refiner.hpp): LNS with the MAWPF space-time A* on the best plan.
// A round is one refinement iteration and `star_quantum` LaCAM* iterations
// (mode both), or one of them alone; bounded by the clock instead of rounds,
// mode both skips LaCAM* in a round while its share of the time spent exceeds
// LacamParams::star_share. A cheaper plan from the search replaces the
// refiner's plan; refinement lowers the bound that the search prunes with.
// Everything runs on the calling thread in a fixed order, so a run bounded
// by rounds is reproducible.
//
// Result::stats added: first_solution_ms, first_solution_soc, soc_over_time
// ("ms:soc;..." at the first solution and at every improvement),
// anytime_rounds, star_rounds (rounds in which LaCAM* ran), star_improvements, refine_iterations, refine_improvements,
// refine_expansions, refine_wasted_expansions, refine_unchanged, refine_weights,
// soc_over_expansions ("5M:soc;10M:soc;..." every 5 M refinement expansions).
#include <functional>
#include <vector>

#include "mawpf/search/distance_table.hpp"
#include "mawpf/solvers/solver.hpp"

namespace mawpf::lacam {

// What the anytime loop needs of the LaCAM search.
struct StarPort {
  // Runs up to `budget` more high-level iterations, pruning nodes that cannot
  // beat `best_soc`; returns a solution when the goal was reached again more
  // cheaply (an empty vector otherwise).
  std::function<std::vector<Config>(long long budget, long long best_soc)> search;
  // The search has nothing left to expand (it proved its best plan optimal
  // with respect to its graph).
  std::function<bool()> exhausted;
};

// Improves `plan` (the first solution, found `first_ms` after the start) in
// place; `star` may be null (mode refine); `distances` are the setup's c*_i
// (lower bounds where not exact). Writes the stats listed above.
void improve(const Instance& instance, DistanceTables& tables, const std::vector<int>& distances,
             const SolveOptions& options, double first_ms, const StarPort* star,
             std::vector<Config>& plan, Stats& stats);

long long sum_of_costs(const std::vector<Config>& plan, const Config& goals);

}  // namespace mawpf::lacam
