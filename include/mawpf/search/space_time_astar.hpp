#pragma once
// Single-agent space-time A* on the MAWPF state graph (paper: "Prioritized
// Planning"): nodes are (state, t), every edge is one legal step (SPEC 3),
// g = t, h = exact single-agent distance to the goal, and each step must be
// free in a ReservationTable of already planned agents (SPEC 4). The path
// found ends at the goal state at the first time t from which the agent can
// hold its goal forever, so it never blocks a reservation made before it.
//
// The search is finite: after step T_static = table.max_time() + 1 the
// reservations no longer change with t, so nodes with t >= T_static are merged
// per state. A goal that cannot be reached thus ends the search with kNoPath.
#include <cstdint>
#include <memory>

#include "mawpf/util/deadline.hpp"
#include "mawpf/search/distance_table.hpp"
#include "mawpf/model/motion_model.hpp"
#include "mawpf/search/reservation_table.hpp"
#include "mawpf/model/state.hpp"

namespace mawpf {

enum class AStarStatus : std::uint8_t { kFound, kNoPath, kTimeout };

struct AStarResult {
  AStarStatus status = AStarStatus::kNoPath;
  Path path;  // Q_0 .. Q_T of the agent when found (Q_0 = start, Q_T = goal)
  std::int64_t expansions = 0;
  std::int64_t generated = 0;
};

// Plans `agent` from `start` (time 0) to `to_goal.goal()` against `table`,
// which must not hold the agent's own path. `to_goal` is the agent's distance
// table (lazily extended by the search). Checks `deadline` every 1024
// expansions and returns kTimeout once it has expired.
//
// Limits for callers that need no path beyond a bound (LaCAM --anytime's
// refinement): with max_cost >= 0 only paths that end (and hold the goal) by
// t = max_cost are sought, kNoPath as soon as the least f exceeds it; with
// max_expansions > 0 the search gives up (kNoPath) after that many expansions.
//
// With weight w > 1 the open list is ordered by max(g + w h, hold time)
// (weighted A*): paths cost at most about w times the optimum, found with far
// fewer expansions; max_cost still prunes by the unweighted f.
struct AStarLimits {
  int max_cost = -1;
  std::int64_t max_expansions = 0;
  double weight = 1.0;
  // Wait jumps on the goal's hold-time plateau (resting on a cell that nobody
  // uses any more is one node up to t = hold time - h); off: one node per step.
  bool wait_jumps = false;
};

// Buffers that a caller running many searches (LaCAM --anytime's refinement:
// thousands per second) keeps between them: the node list, the open list and
// the seen set, which is a dense array of (state, layer) with generation
// stamps when that array is small enough, so that no search allocates, grows
// a hash map or clears memory. Same results with or without it.
class AStarWorkspace {
 public:
  AStarWorkspace();
  ~AStarWorkspace();
  AStarWorkspace(const AStarWorkspace&) = delete;
  AStarWorkspace& operator=(const AStarWorkspace&) = delete;
  struct Buffers;  // private to space_time_astar.cpp
  Buffers& buffers() { return *buffers_; }

 private:
  std::unique_ptr<Buffers> buffers_;
};

AStarResult space_time_astar(const MotionModel& model, DistanceTable& to_goal,
                             const ReservationTable& table, int agent, const AgentState& start,
                             const Deadline& deadline, const AStarLimits& limits = {},
                             AStarWorkspace* workspace = nullptr);

}  // namespace mawpf
