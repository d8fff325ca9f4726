#pragma once
// The "blockers" neighbourhood of LaCAM's refinement: on a congested plan a
// delayed agent's cheaper path usually crosses several other agents' paths,
// so a neighbourhood of the seed and one agent met by a random walk rarely
// frees it. Here the seed's cheaper path of fewest collisions (soft A*,
// solvers/lns2/soft_astar.hpp, arrival bounded by its current cost - 1) names
// the agents in its way; the seed takes that path and they are replanned
// around it.
#include <cstdint>
#include <vector>

#include "mawpf/model/motion_model.hpp"
#include "mawpf/search/distance_table.hpp"
#include "mawpf/search/reservation_table.hpp"
#include "mawpf/util/deadline.hpp"
#include "solvers/lns2/collision_graph.hpp"

namespace mawpf::lacam {

struct Blockers {
  std::vector<int> members;  // the seed and the agents in its way, increasing
  // The seed's cheaper path; empty when none was found within the limits or
  // more agents than max_members are in its way (members is then empty too).
  Path seed_path;
  std::int64_t expansions = 0;  // of the soft search
};

struct BlockersQuery {
  int seed;
  int seed_cost;                // the seed's current cost: the new path arrives before it
  int max_members;              // the seed included
  std::int64_t max_expansions;  // of the soft search (0: no cap)
};

// `table` and `pool` hold the current plan (the seed's path included); the
// table is restored before returning.
Blockers find_blockers(const MotionModel& model, DistanceTable& seed_to_goal,
                       ReservationTable& table, const PathPool& pool, const AgentState& seed_start,
                       const BlockersQuery& query, const Deadline& deadline);

}  // namespace mawpf::lacam
