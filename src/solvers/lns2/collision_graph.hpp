#pragma once
// Pairwise collisions between agents' paths (SPEC 4) and the collision graph
// of LNS2. A path is Q_0..Q_T of one agent; after T the agent holds its last
// state forever (goal-hold), so a path that crosses another agent's goal
// after that agent arrived collides with it.
//
// PathPool keeps every agent's current path plus a per-cell index of the
// agents whose path (goal-hold included) sweeps the cell at some step. Two
// paths can only collide if they share a swept cell (every rule of SPEC 4
// needs one), so the index gives the candidates, and the model's
// CollisionRule (model/step_footprint.hpp) decides step by step.
#include <cstdint>
#include <vector>

#include "mawpf/util/zeroed_array.hpp"
#include "mawpf/model/motion_model.hpp"
#include "mawpf/model/state.hpp"

namespace mawpf {

// First step t (transition Q_t -> Q_t+1) at which the two paths collide, with
// goal-holds; -1 when they never do. Empty paths never collide.
int first_collision(const MotionModel& model, const Path& a, const Path& b);

// Undirected graph on agents: an edge per colliding pair.
class CollisionGraph {
 public:
  explicit CollisionGraph(int num_agents = 0) : adjacency_(num_agents) {}

  int num_agents() const { return static_cast<int>(adjacency_.size()); }
  int num_pairs() const { return num_pairs_; }
  const std::vector<int>& neighbors(int agent) const { return adjacency_[agent]; }
  int degree(int agent) const { return static_cast<int>(adjacency_[agent].size()); }
  bool has_edge(int a, int b) const;
  void add_edge(int a, int b);
  void remove_edge(int a, int b);
  // Removes every edge of `agent`.
  void isolate(int agent);
  // Agents with at least one collision, in increasing order.
  std::vector<int> colliding_agents() const;
  // The connected component of `agent`, in increasing order.
  std::vector<int> component(int agent) const;

 private:
  std::vector<std::vector<int>> adjacency_;  // sorted neighbour lists
  int num_pairs_ = 0;
};

class PathPool {
 public:
  // `model` is not owned and must outlive the pool.
  PathPool(const MotionModel& model, int num_agents);

  int num_agents() const { return static_cast<int>(paths_.size()); }
  const Path& path(int agent) const { return paths_[agent]; }
  const std::vector<Path>& paths() const { return paths_; }
  bool has_path(int agent) const { return !paths_[agent].empty(); }
  // Replaces the agent's path (an empty path removes it).
  void set_path(int agent, Path path);
  // Removes the agent's path and returns it.
  Path take_path(int agent);
  // Agents whose current path (goal-hold included) sweeps `cell`.
  const std::vector<int>& agents_on_cell(int cell) const {
    const std::uint32_t k = cell_list_[cell];
    return k == 0 ? kNoAgents : agent_lists_[k - 1];
  }
  // Longest path length - 1 over all agents (0 when none).
  int makespan() const;

  // Agents (other than `agent`, with a path) whose paths collide with
  // `agent`'s current path, in increasing order.
  std::vector<int> colliding_with(int agent) const;
  // Same, for a path that is not in the pool.
  std::vector<int> colliding_with(int agent, const Path& path) const;
  // Agents other than `agent` that collide with a step from -> to at step t.
  std::vector<int> colliding_with_step(int agent, int t, const AgentState& from,
                                       const AgentState& to) const;
  // The full collision graph of the current paths.
  CollisionGraph build_graph() const;

 private:
  void index_path(int agent, const Path& path, bool add);
  // Calls f(j) once per distinct candidate agent j != agent sharing a cell with `path`.
  template <class F>
  void for_each_candidate(int agent, const Path& path, F&& f) const;

  const MotionModel* model_;
  std::vector<Path> paths_;
  // Per cell, the agents whose path sweeps it: cell_list_[c] - 1 indexes
  // agent_lists_ (0: no list yet). The per-cell index is zero pages until a
  // path reaches the cell (util/zeroed_array.hpp), so a 1,000 x 1,000 map
  // costs nothing before the first deadline check.
  ZeroedArray<std::uint32_t> cell_list_;
  std::vector<std::vector<int>> agent_lists_;
  static inline const std::vector<int> kNoAgents{};
  std::vector<int>& list_of(int cell) {
    std::uint32_t& k = cell_list_[cell];
    if (k == 0) {
      agent_lists_.emplace_back();
      k = static_cast<std::uint32_t>(agent_lists_.size());
    }
    return agent_lists_[k - 1];
  }
  mutable std::vector<std::uint32_t> stamp_;   // per agent: dedup scratch of candidate scans
  mutable std::uint32_t stamp_value_ = 0;
};

}  // namespace mawpf
