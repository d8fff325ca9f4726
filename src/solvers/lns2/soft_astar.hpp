#pragma once
// Soft space-time A* for LNS2 (paper, "MAPF Large Neighborhood Search"): the
// single-agent search of PP on the MAWPF state graph, but a step that meets
// other agents' reservations is allowed at a penalty, the number of
// conflicting cells it sweeps (ReservationTable::count_conflicts). The search
// minimises (collisions, then arrival time) lexicographically: A* ordered by
// (collisions, g + h), with h the exact single-agent distance (consistent, so
// the first expansion of a node is optimal and nodes are never reopened).
//
// Goal-hold as in PP, made soft: the path may end at the goal state at any
// time T; every later step at which another agent's reservation crosses the
// goal cell adds one collision (the agent holds its goal forever).
//
// Bounded: the optional arrival bound (SoftAStarLimits::max_arrival) caps
// the horizon; and from layer L = min(table.max_time() + 1, horizon cap) on, the time
// layers are merged per state (beyond max_time() + 1 the table is static, so
// this loses nothing; a smaller cap trades optimality for a smaller search).
// The deadline is checked every 256 expansions and before the seen-table
// grows (a rehash of a big search is the longest pause between checks).
#include <cstdint>

#include "mawpf/util/deadline.hpp"
#include "mawpf/search/distance_table.hpp"
#include "mawpf/model/motion_model.hpp"
#include "mawpf/search/reservation_table.hpp"
#include "mawpf/search/space_time_astar.hpp"
#include "mawpf/model/state.hpp"

namespace mawpf {

struct SoftAStarResult {
  AStarStatus status = AStarStatus::kNoPath;
  Path path;  // Q_0 .. Q_T (Q_0 = start, Q_T = goal) when found
  int collisions =
      0;  // penalty of the path: conflicting cells of its steps + goal crossings after T
  std::int64_t expansions = 0;
  std::int64_t generated = 0;
};

struct SoftAStarLimits {
  // Time layers from this one on are merged per state; < 0: no cap beyond
  // the table's own static layer (max_time() + 1).
  int horizon_cap = -1;
  // Paths arrive at the goal by this time: nodes with g + h > max_arrival are
  // not generated (raised to the start's distance if smaller); < 0: no bound.
  // The search then minimises (collisions, arrival) over paths that arrive by
  // max_arrival, and explores only states within that detour of the start
  // and goal, instead of every state of every layer.
  int max_arrival = -1;
  // Two-stage bound: after `tighten_after` expansions the bound becomes
  // `tight_arrival` (if >= 0). Nodes beyond it are then dropped when popped;
  // their successors lie beyond it too (h is consistent), so from there on the
  // search is exactly the tight-bound search. A wide first bound lets cheap
  // searches wait as long as they need; the budget keeps costly ones bounded.
  int tight_arrival = -1;
  std::int64_t tighten_after = 0;
  // Expansions after which the search gives up (kNoPath); 0: no cap. For
  // callers that want a cheap answer or none (LaCAM's refinement).
  std::int64_t max_expansions = 0;
};

// Plans `agent` from `start` (time 0) to `to_goal.goal()` against `table`,
// which must not hold the agent's own path. kNoPath only when the goal is not
// reachable at all (then no soft path exists either).
SoftAStarResult soft_space_time_astar(const MotionModel& model, DistanceTable& to_goal,
                                      const ReservationTable& table, int agent,
                                      const AgentState& start, const Deadline& deadline,
                                      const SoftAStarLimits& limits = {});

}  // namespace mawpf
