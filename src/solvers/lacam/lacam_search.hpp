#pragma once
// The LaCAM search (see mawpf/solvers/lacam.hpp), shared by lacam.cpp (the
// search) and lacam_anytime.cpp (what --anytime adds to it: LaCAM* after the
// first solution). Private to the solver.
#include <cstdint>
#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <unordered_set>
#include <vector>

#include "mawpf/search/distance_table.hpp"
#include "mawpf/solvers/solver.hpp"
#include "solvers/lacam/endgame.hpp"
#include "solvers/lacam/progress.hpp"
#include "solvers/lacam/lacam_star.hpp"
#include "solvers/lacam/portfolio.hpp"
#include "solvers/pibt/pibt_generator.hpp"
#include "solvers/solver_setup.hpp"

namespace mawpf::lacam::detail {

// A constraint node of a high-level node's tree: at depth d it fixes agent
// order[d-1] to `state` (a MotionModel index) in Q_1, on top of the
// constraints of its parent (-1 for the root, which constrains nothing).
struct LowNode {
  std::int32_t parent;
  std::uint32_t state;
};

struct HighNode {
  std::int32_t parent = -1;
  std::uint32_t edge_begin = 0;  // macro: intermediate configs Q_1..Q_{L-1} in edges_
  std::uint32_t edge_count = 0;
  std::uint32_t steps = 0;  // plan steps from the start to this node's configuration
  std::vector<float> priorities;
  // The constraint tree in creation order, which is BFS order: the FIFO of
  // unvisited constraint nodes is [tree_head, size). A deque grows without
  // copying (no latency spikes when a tree reaches millions of nodes).
  std::deque<LowNode> tree;
  std::size_t tree_head = 0;
  bool exhausted() const { return tree_head == tree.size(); }
};

class Search {
 public:
  // With `shared`, the search uses that setup's tables, c*_i and lower bound
  // (prepared already and only read: complete tables, parallel_searches.hpp)
  // instead of a setup of its own. Not owned.
  Search(const Instance& instance, const SolveOptions& options, SolverSetup* shared = nullptr);
  Result run();
  // run() in parts, for parallel searches: begin() prepares the setup (if
  // its own) and the root; advance(until) then expands nodes until the
  // search ends (its result) or has made `until` PIBT calls (nullopt: call
  // again with a larger bound to go on; the search is the same as run()'s).
  std::optional<Result> begin();
  std::optional<Result> advance(long long until);
  SolverSetup& setup() { return setup_; }
  long long pibt_calls() const { return generator_.stats().pibt_calls; }
  int commit_steps() const { return commit_steps_; }  // LacamParams::commit_steps resolved
  // Races LNS2 for the first solution (portfolio.hpp); not owned.
  void set_race(FirstPlanRace* race) { race_ = race; }

 private:
  // Packed configurations: node k is configs_[k*n .. k*n+n).
  struct ConfigKeyHash {
    const Search* s;
    std::size_t operator()(std::int32_t id) const noexcept { return s->hash_config(id); }
  };
  struct ConfigKeyEq {
    const Search* s;
    bool operator()(std::int32_t a, std::int32_t b) const noexcept { return s->same_config(a, b); }
  };

  std::size_t hash_config(std::int32_t id) const;
  bool same_config(std::int32_t a, std::int32_t b) const;
  const std::uint32_t* packed(std::int32_t id) const { return configs_.data() + static_cast<std::size_t>(id) * n_; }
  void pack(const Config& q, std::vector<std::uint32_t>& out) const;
  void unpack(const std::uint32_t* p, Config& q) const;

  std::int32_t add_node(const std::vector<Config>& edge, std::int32_t parent);
  void star_record(const std::vector<Config>& edge, std::int32_t parent, std::int32_t to,
                   bool known);
  void step(std::int32_t id);
  Result solved(std::int32_t goal);
  // LNS2's plan won the race: refined as the first solution (no LaCAM*).
  Result adopt(std::vector<Config> plan, double first_ms);
  std::vector<Config> star_search(long long budget, long long best_soc);
  void watch_progress(std::int32_t created);
  bool try_endgame();
  bool out_of_work() const {
    const long long cap = options_->params.lacam.max_pibt_calls;
    return cap > 0 && generator_.stats().pibt_calls >= cap;
  }
  ProgressSnapshot snapshot() const;
  bool is_goal(std::int32_t id) const;
  int agents_away(std::int32_t id) const;  // agents of node `id` not on their goal states
  void load_top(std::int32_t id);
  int collect_constraints(std::int32_t id, std::size_t low);
  void expand_low(std::int32_t id, std::size_t low, int depth);
  bool successor(int depth, std::vector<Config>& edge);
  int root_commit_steps();  // configurations a first expansion of top_ commits
  std::vector<Config> backtrack(std::int32_t id) const;
  Result finish(SolveStatus status, std::vector<Config> plan) const;

  const Instance* instance_;
  const SolveOptions* options_;
  const MotionModel* model_;
  int n_;
  bool macro_;
  int commit_steps_;  // LacamParams::commit_steps resolved for the map
  int far_commit_steps_;  // LacamParams::far_commit_steps resolved (0: off)
  long long far_commits_ = 0;  // first expansions that committed far_commit_steps_
  std::unique_ptr<SolverSetup> own_setup_;  // null with a shared setup
  SolverSetup& setup_;
  DistanceTables& dist_;
  pibt::Generator generator_;
  std::mt19937_64 rng_;

  std::vector<std::uint32_t> configs_;
  std::vector<std::uint32_t> edges_;
  std::vector<HighNode> nodes_;
  long long low_nodes_ = 0;
  std::unordered_set<std::int32_t, ConfigKeyHash, ConfigKeyEq> explored_;
  std::vector<std::int32_t> open_;

  // The decoded configuration and order of the node being expanded.
  std::int32_t top_ = -1;
  Config top_config_;
  std::vector<int> top_order_;
  std::vector<pibt::Constraint> constraints_;
  std::vector<Config> edge_scratch_;
  Config fixed_config_;
  long long checks_ = 0, check_failures_ = 0;
  std::uint32_t deepest_ = 0;  // most plan steps to a node so far (the output reserve, SPEC 7)

  // Restarts on stagnation: when `patience_` PIBT calls pass without a new
  // node of smaller h (sum of distances to goal), the root is pushed on top
  // of the stack again (the explored table and all nodes are kept, so the
  // search stays complete); the patience doubles after each restart. With
  // LacamParams::restart_after_descent it is also at least `descent_`, the
  // PIBT calls from the last (re)start to the best node.
  long long patience_ = 0;  // LacamParams::initial_patience at first
  long long since_best_ = 0;
  long long since_restart_ = 0;
  long long descent_ = 0;
  long long calls_seen_ = 0;
  long long best_h_ = std::numeric_limits<long long>::max();
  long long restarts_ = 0;
  std::int32_t best_id_ = -1;  // the node of best_h_
  // Endgame: the next check once the PIBT calls reach endgame_next_; the
  // attempts so far, and those that added no node.
  std::unique_ptr<Endgame> endgame_;
  long long endgame_next_ = 0;
  int endgame_attempt_ = 0;
  int endgame_failures_ = 0;
  Progress progress_;  // the -v 1 line, about once a second

  // --anytime with LaCAM*: g-values and known edges from the start (the
  // search itself is unchanged until the first solution), rewiring after it.
  bool star_on_ = false;
  bool after_first_ = false;
  StarGraph star_;
  std::int32_t goal_id_ = -1;
  std::int64_t reported_g_ = 0;  // g of the goal when last handed out
  FirstPlanRace* race_ = nullptr;
};

}  // namespace mawpf::lacam::detail
