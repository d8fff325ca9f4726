#include "mawpf/solvers/lacam.hpp"

#include <algorithm>
#include <deque>
#include <limits>
#include <random>
#include <unordered_set>

#include "mawpf/util/shuffle.hpp"
#include "solvers/pibt/pibt_generator.hpp"
#include "solvers/solver_setup.hpp"

namespace mawpf::lacam {
namespace {

// A constraint node of a high-level node's tree: at depth d it fixes agent
// order[d-1] to `state` (a MotionModel index) in Q_1, on top of the
// constraints of its parent (-1 for the root, which constrains nothing).
struct LowNode {
  std::int32_t parent;
  std::uint32_t state;
};

// Work (PIBT calls, deterministic unlike time) without progress before the
// first restart; about a second of generator work on a laptop core.
constexpr long long kInitialPatience = 300000;

struct HighNode {
  std::int32_t parent = -1;
  std::uint32_t edge_begin = 0;  // macro: intermediate configs Q_1..Q_{L-1} in edges_
  std::uint32_t edge_count = 0;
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
  Search(const Instance& instance, const SolveOptions& options);
  Result run();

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
  void watch_progress(std::int32_t created);
  bool is_goal(std::int32_t id) const;
  void load_top(std::int32_t id);
  int collect_constraints(std::int32_t id, std::size_t low);
  void expand_low(std::int32_t id, std::size_t low, int depth);
  bool successor(int depth, std::vector<Config>& edge);
  std::vector<Config> backtrack(std::int32_t id) const;
  Result finish(SolveStatus status, std::vector<Config> plan) const;

  const Instance* instance_;
  const SolveOptions* options_;
  const MotionModel* model_;
  int n_;
  bool macro_;
  SolverSetup setup_;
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
  Config fixed_config_;
  long long checks_ = 0, check_failures_ = 0;

  // Restarts on stagnation: when `patience_` PIBT calls pass without a new
  // node of smaller h (sum of distances to goal), the root is pushed on top
  // of the stack again (the explored table and all nodes are kept, so the
  // search stays complete); the patience doubles after each restart.
  long long patience_ = kInitialPatience;
  long long since_best_ = 0;
  long long calls_seen_ = 0;
  long long best_h_ = std::numeric_limits<long long>::max();
  long long restarts_ = 0;
};

Search::Search(const Instance& instance, const SolveOptions& options)
    : instance_(&instance),
      options_(&options),
      model_(instance.model.get()),
      n_(instance.num_agents()),
      macro_(options.params.lacam.macro),
      setup_(instance, options),
      dist_(setup_.tables()),
      generator_(instance, dist_, options.params.pibt, options.seed, &options.deadline),
      rng_(options.seed ^ 0x6c6163616d4d4157ULL),
      explored_(1024, ConfigKeyHash{this}, ConfigKeyEq{this}) {}

std::size_t Search::hash_config(std::int32_t id) const {
  const std::uint32_t* p = packed(id);
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (int i = 0; i < n_; ++i) h = (h ^ p[i]) * 0x100000001b3ULL;
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  return static_cast<std::size_t>(h);
}

bool Search::same_config(std::int32_t a, std::int32_t b) const {
  return std::equal(packed(a), packed(a) + n_, packed(b));
}

void Search::pack(const Config& q, std::vector<std::uint32_t>& out) const {
  for (const AgentState& s : q) out.push_back(model_->index(s));
}

void Search::unpack(const std::uint32_t* p, Config& q) const {
  q.resize(n_);
  for (int i = 0; i < n_; ++i) q[i] = model_->state_at(p[i]);
}

// Appends a node whose configuration is edge.back(); returns its id, or -1
// when that configuration is already explored.
std::int32_t Search::add_node(const std::vector<Config>& edge, std::int32_t parent) {
  const auto id = static_cast<std::int32_t>(nodes_.size());
  pack(edge.back(), configs_);
  if (explored_.count(id) != 0) {
    configs_.resize(static_cast<std::size_t>(id) * n_);
    return -1;
  }
  explored_.insert(id);
  HighNode node;
  node.parent = parent;
  node.edge_begin = static_cast<std::uint32_t>(edges_.size() / std::max(n_, 1));
  node.edge_count = static_cast<std::uint32_t>(edge.size() - 1);
  for (std::size_t t = 0; t + 1 < edge.size(); ++t) pack(edge[t], edges_);
  if (parent < 0) {
    node.priorities = pibt::initial_priorities(*instance_, dist_);
  } else {
    node.priorities = nodes_[parent].priorities;
    pibt::update_priorities(edge.back(), instance_->goals, node.priorities);
  }
  node.tree.push_back(LowNode{-1, 0});
  ++low_nodes_;
  nodes_.push_back(std::move(node));
  open_.push_back(id);
  return id;
}

void Search::watch_progress(std::int32_t created) {
  since_best_ += generator_.stats().pibt_calls - calls_seen_ + 1;
  calls_seen_ = generator_.stats().pibt_calls;
  if (created >= 0) {
    const std::uint32_t* p = packed(created);
    long long h = 0;
    for (int i = 0; i < n_; ++i) h += dist_.agent(i).get_index(p[i]);
    if (h < best_h_) {
      best_h_ = h;
      since_best_ = 0;
    }
  }
  if (since_best_ <= patience_ || nodes_[0].exhausted()) return;
  open_.push_back(0);
  ++restarts_;
  since_best_ = 0;
  patience_ *= 2;
  best_h_ = std::numeric_limits<long long>::max();
}

bool Search::is_goal(std::int32_t id) const {
  const std::uint32_t* p = packed(id);
  for (int i = 0; i < n_; ++i) {
    if (p[i] != model_->index(instance_->goals[i])) return false;
  }
  return true;
}

void Search::load_top(std::int32_t id) {
  if (top_ == id) return;
  top_ = id;
  unpack(packed(id), top_config_);
  top_order_ = pibt::priority_order(nodes_[id].priorities);
}

// The constraints of constraint node `low` of node `id` (into constraints_);
// returns its depth.
int Search::collect_constraints(std::int32_t id, std::size_t low) {
  const std::deque<LowNode>& tree = nodes_[id].tree;
  int depth = 0;
  for (auto k = static_cast<std::int32_t>(low); tree[k].parent >= 0; k = tree[k].parent) ++depth;
  constraints_.clear();
  int d = depth;
  for (auto k = static_cast<std::int32_t>(low); tree[k].parent >= 0; k = tree[k].parent) {
    constraints_.push_back(pibt::Constraint{top_order_[--d], model_->state_at(tree[k].state)});
  }
  return depth;
}

// Grows the constraint tree below `low`: agent order[depth] is fixed to each
// successor of its state that is no dead end and can still reach its goal.
void Search::expand_low(std::int32_t id, std::size_t low, int depth) {
  if (depth >= n_) return;
  const int agent = top_order_[depth];
  std::deque<LowNode>& tree = nodes_[id].tree;
  const auto first = static_cast<std::ptrdiff_t>(tree.size());
  DistanceTable& table = dist_.agent(agent);
  model_->for_each_successor(top_config_[agent], [&](const AgentState& next) {
    if (next.speed > 0 && !model_->stop_path_is_free(next)) return;
    if (table.get(next) == DistanceTable::kUnreachable) return;
    tree.push_back(LowNode{static_cast<std::int32_t>(low), model_->index(next)});
  });
  portable_shuffle(tree.begin() + first, tree.end(), rng_);
  low_nodes_ += static_cast<long long>(tree.size()) - first;
}

// The edge (Q_1 or Q_1..Q_L) generated under constraints_ (of that depth).
bool Search::successor(int depth, std::vector<Config>& edge) {
  if (depth >= n_) {
    // Everything fixed: take Q_1 as is when the step is collision-free.
    ++checks_;
    fixed_config_.assign(n_, AgentState{});
    for (const auto& c : constraints_) fixed_config_[c.agent] = c.first;
    if (!generator_.step_is_free(top_config_, fixed_config_)) {
      ++check_failures_;
      return false;
    }
    edge.assign(1, fixed_config_);
    return true;
  }
  if (!generator_.generate(top_config_, top_order_, constraints_, edge, options_->deadline)) return false;
  if (!macro_) edge.resize(1);
  return true;
}

std::vector<Config> Search::backtrack(std::int32_t id) const {
  std::vector<Config> plan;
  Config q;
  for (std::int32_t k = id; k >= 0; k = nodes_[k].parent) {
    unpack(packed(k), q);
    plan.push_back(q);
    const HighNode& node = nodes_[k];
    for (std::uint32_t t = node.edge_count; t-- > 0;) {
      unpack(edges_.data() + static_cast<std::size_t>(node.edge_begin + t) * n_, q);
      plan.push_back(q);
    }
  }
  std::reverse(plan.begin(), plan.end());
  return plan;
}

Result Search::finish(SolveStatus status, std::vector<Config> plan) const {
  Result result = setup_.make_result(status);
  if (status == SolveStatus::kSolved) result.plan = std::move(plan);
  const auto& g = generator_.stats();
  result.stats.set("horizon", static_cast<long long>(generator_.horizon()));
  result.stats.set("macro", static_cast<long long>(macro_ ? 1 : 0));
  result.stats.set("hl_nodes", static_cast<long long>(nodes_.size()));
  result.stats.set("ll_nodes", low_nodes_);
  result.stats.set("generator_calls", g.calls + checks_);
  result.stats.set("generator_failures", g.failures + check_failures_);
  result.stats.set("pibt_calls", g.pibt_calls);
  result.stats.set("restarts", restarts_);
  return result;
}

Result Search::run() {
  if (!generator_.ready()) return finish(SolveStatus::kTimeout, {});  // stopped at the deadline
  if (const auto stop = setup_.prepare()) return finish(*stop, {});
  add_node({instance_->starts}, -1);
  std::vector<Config> edge;
  while (!open_.empty()) {
    if (options_->deadline.expired()) return finish(SolveStatus::kTimeout, {});
    const std::int32_t id = open_.back();
    if (is_goal(id)) return finish(SolveStatus::kSolved, backtrack(id));
    HighNode& node = nodes_[id];
    if (node.exhausted()) {
      open_.pop_back();  // a duplicate entry (restart) pops at once
      std::deque<LowNode>().swap(node.tree);
      node.tree_head = 0;
      node.priorities = {};
      continue;
    }
    const std::size_t low = node.tree_head++;
    load_top(id);
    const int depth = collect_constraints(id, low);
    expand_low(id, low, depth);
    const bool created = successor(depth, edge) && add_node(edge, id) >= 0;
    watch_progress(created ? static_cast<std::int32_t>(nodes_.size()) - 1 : -1);
  }
  return finish(SolveStatus::kUnsolvable, {});
}

}  // namespace

Result solve(const Instance& instance, const SolveOptions& options) {
  Search search(instance, options);
  return search.run();
}

}  // namespace mawpf::lacam
