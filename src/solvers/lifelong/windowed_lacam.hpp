#pragma once
// Windowed LaCAM for the lifelong planner (`mawpf lifelong --planner lacam`):
// a depth-limited LaCAM high-level search over configurations from the
// current one, with PIBT for MAWPF (pibt::Generator) as its configuration
// generator and the lifelong goal tables as its distances.
//
// - A high-level node is a configuration at depth d (steps from the current
//   configuration) with PIBT's dynamic priorities carried along its path and a
//   LaCAM constraint tree (agents fixed to a first state, in priority order,
//   children shuffled with the search's rng).
// - Open list: a stack (DFS, as LaCAM). A successor equal to a configuration
//   seen in this search is dropped (LaCAM re-inserts it; here a repeat is a
//   loop inside the window, so the next constraint of the node is tried).
// - Goal test: a node at depth W ("W steps planned") whose sum of distances
//   h is below the current configuration's; the search stops there. Else it
//   runs until `nodes` generator calls (or the step's deadline) and keeps
//   the deepest node, then the smallest h.
// - Result: the path to that node; the caller commits its first step(s).
//   Every configuration on it came from a successful generator call from its
//   parent, so the path is a legal collision-free chain.
#include <cstdint>
#include <deque>
#include <random>
#include <unordered_map>
#include <vector>

#include "mawpf/model/instance.hpp"
#include "mawpf/search/distance_table.hpp"
#include "mawpf/util/deadline.hpp"
#include "solvers/pibt/pibt_generator.hpp"

namespace mawpf::lifelong {

struct WindowStats {
  long long searches = 0;        // plan() calls
  long long generator_calls = 0;  // high-level successors tried
  long long nodes = 0;            // high-level nodes created
  long long goals = 0;            // searches that met the goal test
};

class WindowedLacam {
 public:
  // `instance`, `dist` and `generator` are not owned and must outlive this.
  WindowedLacam(const Instance& instance, DistanceTables& dist, pibt::Generator& generator, int window,
                long long nodes, std::uint64_t seed);
  // Searches from `from` with agent priorities `priorities`. True: `out`
  // holds Q_1..Q_k (1 <= k <= W) of the best path found.
  bool plan(const Config& from, const std::vector<double>& priorities, const Deadline& deadline,
            std::vector<Config>& out);
  const WindowStats& stats() const { return stats_; }

 private:
  struct LowNode {
    std::int32_t parent;  // -1: the root (no constraint)
    std::int32_t depth;   // constraints on the path from the root
    AgentState state;     // first state of agent order[depth - 1]
  };
  struct Node {
    Config q;
    std::int32_t parent;
    int depth;
    long long h;
    std::vector<double> priorities;
    std::vector<int> order;
    std::deque<LowNode> tree;
    std::size_t head = 0;
  };

  std::int32_t add_node(Config q, std::int32_t parent, std::vector<double> priorities);
  bool seen(const Config& q) const;
  long long h_of(const Config& q);
  void expand_low(Node& node, std::size_t low);
  void collect_constraints(const Node& node, std::size_t low);
  bool better(std::int32_t a, std::int32_t b) const;

  const Instance* instance_;
  const MotionModel* model_;
  DistanceTables* dist_;
  pibt::Generator* generator_;
  int window_;
  long long budget_;
  std::mt19937_64 rng_;
  WindowStats stats_;
  std::vector<Node> nodes_;
  std::unordered_multimap<std::uint64_t, std::int32_t> seen_;  // config hash -> node
  std::vector<pibt::Constraint> constraints_;
  std::vector<Config> edge_;
};

}  // namespace mawpf::lifelong
