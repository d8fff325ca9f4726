#include "solvers/lacam/blockers.hpp"

#include <algorithm>

#include "solvers/lns2/soft_astar.hpp"
#include "solvers/solver_setup.hpp"

namespace mawpf::lacam {

Blockers find_blockers(const MotionModel& model, DistanceTable& seed_to_goal,
                       ReservationTable& table, const PathPool& pool, const AgentState& seed_start,
                       const BlockersQuery& query, const Deadline& deadline) {
  Blockers out;
  if (query.seed_cost < 1) return out;
  const Path& own = pool.path(query.seed);
  table.remove_path(query.seed, own);
  SoftAStarLimits limits;
  limits.max_arrival = query.seed_cost - 1;
  limits.max_expansions = query.max_expansions;
  SoftAStarResult r =
      soft_space_time_astar(model, seed_to_goal, table, query.seed, seed_start, deadline, limits);
  table.reserve_path(query.seed, own);
  out.expansions = r.expansions;
  // The soft search raises the bound to the start's distance: a path that is
  // not cheaper is no use.
  if (r.status != AStarStatus::kFound || path_cost(r.path) >= query.seed_cost) return out;
  std::vector<int> in_way = pool.colliding_with(query.seed, r.path);
  if (static_cast<int>(in_way.size()) + 1 > query.max_members) return out;
  out.members = std::move(in_way);
  out.members.insert(std::lower_bound(out.members.begin(), out.members.end(), query.seed),
                     query.seed);
  out.seed_path = std::move(r.path);
  return out;
}

}  // namespace mawpf::lacam
