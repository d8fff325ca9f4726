#pragma once
// c*_i without a full distance table: A* forward from the start over the
// MAWPF state graph, guided by an admissible bound built from 4-connected cell
// distances to the goal cell. Large fleets use capped tables (exact only near
// the goal, DistanceTable's exact_radius); this keeps soc_lb exact for them
// at a small fraction of a full backward search per agent.
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "mawpf/model/instance.hpp"
#include "mawpf/model/motion_model.hpp"
#include "mawpf/search/distance_table.hpp"
#include "mawpf/search/kinematic_bound.hpp"
#include "mawpf/util/deadline.hpp"

namespace mawpf {

// The exact distance from a start to a goal state (SPEC 5) by A* with the
// KinematicBound (bucketed by f, deepest first, reopening when a cheaper way
// in is found, so the bound need not be consistent). One search serves many
// agents of one model: its state-sized scratch is reset by the states it
// touched, so no page of it is faulted in twice.
class ExactDistanceSearch {
 public:
  explicit ExactDistanceSearch(const MotionModel& model);
  // `cell_distance`: 4-connected cell distances to the goal cell per passable
  // index (CellDistances::kUnreachable outside the goal's component). Returns the distance, -1 when there is no
  // path, or nullopt when the deadline passed first (checked every few
  // thousand expansions).
  std::optional<int> run(const CellDistances& cell_distance, const AgentState& start,
                         const AgentState& goal, const Deadline& deadline);
  long long expansions() const { return expansions_; }  // over all runs
  // After a run cut short by the deadline: a lower bound on its distance,
  // the f of the states being expanded (every cheaper path was ruled out).
  int proven_bound() const { return proven_bound_; }

 private:
  void clear();

  const MotionModel* model_;
  KinematicBound bound_;
  std::vector<std::uint16_t> g_plus_one_;  // per state: g + 1, 0 = not reached
  std::vector<std::uint32_t> touched_;
  struct Entry {
    std::uint32_t state;
    std::uint16_t g;
  };
  std::vector<std::vector<Entry>> buckets_;
  long long expansions_ = 0;
  int proven_bound_ = 0;
};

struct StartDistances {
  // c*_i per agent, or for the agents whose search did not end within the
  // budget a lower bound on it (KinematicBound, or what the cut A* proved).
  // kUnreachable entries mean no path.
  std::vector<int> distances;
  int exact_agents = 0;
  bool all_exact() const { return exact_agents == static_cast<int>(distances.size()); }
};

// c*_i of every agent from its table where the table knows it exactly (exact
// tables, or starts within a capped table's radius), else by ExactDistanceSearch
// on `threads` threads until `budget` expires (on a 1000 x 1000 map one A*
// can take seconds). `on_settled` runs (on the caller's or a worker's
// thread) once per agent whose c*_i is known: a progress hook, so that
// settled / agents is the share done.
StartDistances exact_start_distances(const Instance& instance, DistanceTables& tables, int threads,
                                     const Deadline& budget, const std::function<void()>& on_settled = {});

}  // namespace mawpf
