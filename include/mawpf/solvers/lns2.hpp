#pragma once
// LNS2 for MAWPF (paper, "MAPF Large Neighborhood Search (LNS2)"; Li et al.,
// AAAI 2022): soft prioritized planning gives paths that may collide; then
// destroy and repair, replanning a neighbourhood of agents with the soft
// space-time A* (soft_astar.hpp), until no pair of agents collides or the
// deadline. With Lns2Params::refine the collision-free plan is then improved
// on sum-of-costs (MAPF-LNS with prioritized replanning under hard
// constraints) until the deadline.
//
// Every soft search is bounded (see Lns2Params): it first runs as PP's search
// would (no arrival bound, time layers merged past the table's last step) for
// a budget of expansions, then falls back to an arrival bound of c*_i plus a
// slack (or the agent's previous path length plus a growth), which caps the
// horizon and so the cost of proving that a collision-free path does not exist.
//
// Result::stats: lns_iterations, initial_collisions (colliding pairs after the
// soft PP), final_collisions, collisions_over_time ("ms:pairs;..." at the
// start of the repair and at every improvement), and, once solved,
// first_solution_ms / first_solution_soc; with refine also refine_iterations and
// soc_over_time ("ms:soc;..." at the first solution and at every improvement).
#include "mawpf/solvers/solver.hpp"

namespace mawpf::lns2 {

Result solve(const Instance& instance, const SolveOptions& options);

}  // namespace mawpf::lns2
