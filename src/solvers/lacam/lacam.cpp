#include "mawpf/solvers/lacam.hpp"

#include <algorithm>
#include <deque>
#include <limits>
#include <memory>
#include <random>
#include <unordered_set>

#include "mawpf/util/background_release.hpp"
#include "mawpf/util/hash.hpp"
#include "mawpf/util/shuffle.hpp"
#include "solvers/lacam/lacam_search.hpp"
#include "solvers/lacam/parallel_searches.hpp"
#include "solvers/pibt/pibt_generator.hpp"

namespace mawpf::lacam {
namespace detail {

Search::Search(const Instance& instance, const SolveOptions& options, SolverSetup* shared)
    : instance_(&instance),
      options_(&options),
      model_(instance.model.get()),
      n_(instance.num_agents()),
      macro_(options.params.lacam.macro),
      commit_steps_(resolved_commit_steps(options.params.lacam.commit_steps, instance.grid->corridor_share(),
                                          options.params.pibt.horizon, instance.model->vmax())),
      far_commit_steps_(resolved_far_commit_steps(options.params.lacam, n_, instance.grid->corridor_share(),
                                                  options.params.pibt.horizon, instance.model->vmax(),
                                                  commit_steps_)),
      own_setup_(shared ? nullptr : std::make_unique<SolverSetup>(instance, options)),
      setup_(shared ? *shared : *own_setup_),
      dist_(setup_.tables()),
      generator_(instance, dist_, push_limit_for(options.params.pibt, true), options.seed, &options.deadline),
      rng_(options.seed ^ 0x6c6163616d4d4157ULL),
      explored_(1024, ConfigKeyHash{this}, ConfigKeyEq{this}),
      progress_(options),
      star_on_(options.params.lacam.anytime &&
               options.params.lacam.anytime_mode != AnytimeMode::kRefine) {
  patience_ = options.params.lacam.initial_patience;
  endgame_next_ = options.params.lacam.endgame_patience;
  if (options.params.lacam.endgame) {
    endgame_ = std::make_unique<Endgame>(instance, options);
  }
}

std::size_t Search::hash_config(std::int32_t id) const {
  const std::uint32_t* p = packed(id);
  WordHasher h;
  for (int i = 0; i < n_; ++i) h.add(p[i]);
  return static_cast<std::size_t>(h.value());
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
  if (const auto known = explored_.find(id); known != explored_.end()) {
    const std::int32_t known_id = *known;
    configs_.resize(static_cast<std::size_t>(id) * n_);
    if (star_on_) star_record(edge, parent, known_id, true);
    return -1;
  }
  explored_.insert(id);
  if (star_on_) star_record(edge, parent, id, false);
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
    node.steps = nodes_[parent].steps + static_cast<std::uint32_t>(edge.size());
  }
  if (node.steps > deepest_ && goal_id_ < 0) {
    // A plan found from here has at least this many steps to write: leave
    // the time for that before the deadline (SPEC 7), as LNS2 does. After
    // the first solution --anytime reserves for its best plan instead.
    // Parallel searches share the reserve: the deepest node of any counts.
    deepest_ = node.steps;
    options_->deadline.reserve_at_least_for_plan(static_cast<std::size_t>(deepest_ + 1) * static_cast<std::size_t>(n_));
  }
  node.tree.push_back(LowNode{-1, 0});
  ++low_nodes_;
  nodes_.push_back(std::move(node));
  open_.push_back(id);
  return id;
}

void Search::watch_progress(std::int32_t created) {
  const long long spent = generator_.stats().pibt_calls - calls_seen_ + 1;
  since_best_ += spent;
  since_restart_ += spent;
  calls_seen_ = generator_.stats().pibt_calls;
  if (created >= 0) {
    const std::uint32_t* p = packed(created);
    long long h = 0;
    for (int i = 0; i < n_; ++i) h += dist_.agent(i).get_index(p[i]);
    if (h < best_h_) {
      best_h_ = h;
      best_id_ = created;
      since_best_ = 0;
      descent_ = since_restart_;
    }
  }
  // A restart costs about the descent to the best node again: at 6,000 agents
  // on warehouse-20-40-10-2-2 one threw away 50 s of search with 5,295 agents
  // at their goals after a second without progress.
  const long long wait =
      options_->params.lacam.restart_after_descent ? std::max(patience_, descent_) : patience_;
  if (since_best_ <= wait || nodes_[0].exhausted()) return;
  open_.push_back(0);
  ++restarts_;
  since_best_ = 0;
  since_restart_ = 0;
  descent_ = 0;
  patience_ *= 2;
  best_h_ = std::numeric_limits<long long>::max();
  best_id_ = -1;
}

// The endgame (endgame.hpp) from the best node, once every endgame_patience
// PIBT calls (doubling with each attempt that added nothing) while that node
// has at most endgame_max_agents agents away from their goals (or the share
// endgame_max_agents_share of them, if more). True when it
// added a node, which is then the top of the stack.
bool Search::try_endgame() {
  const long long calls = generator_.stats().pibt_calls;
  if (!endgame_ || best_id_ < 0 || calls < endgame_next_) return false;
  const LacamParams& params = options_->params.lacam;
  endgame_next_ = calls + (params.endgame_patience << std::min(endgame_failures_, params.endgame_max_doublings));
  const auto share = static_cast<int>(params.endgame_max_agents_share * n_);
  if (agents_away(best_id_) > std::max(params.endgame_max_agents, share)) return false;
  Config q;
  unpack(packed(best_id_), q);
  std::vector<Config> steps = endgame_->plan(q, endgame_attempt_++, options_->deadline);
  if (steps.size() >= 2) {
    steps.erase(steps.begin());  // Q_0 is the node's own configuration
    if (add_node(steps, best_id_) >= 0) return true;
  }
  ++endgame_failures_;
  return false;
}

ProgressSnapshot Search::snapshot() const {
  ProgressSnapshot s;
  s.hl_nodes = static_cast<long long>(nodes_.size());
  s.pibt_calls = generator_.stats().pibt_calls;
  s.restarts = restarts_;
  s.endgame_attempts = endgame_ ? endgame_->stats().attempts : 0;
  s.best_h = best_h_ == std::numeric_limits<long long>::max() ? -1 : best_h_;
  s.agents = n_;
  if (!open_.empty()) s.at_goal = n_ - agents_away(open_.back());
  return s;
}

int Search::agents_away(std::int32_t id) const {
  const std::uint32_t* p = packed(id);
  int away = 0;
  for (int i = 0; i < n_; ++i) away += p[i] != model_->index(instance_->goals[i]) ? 1 : 0;
  return away;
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
  pibt::for_each_live_successor(*model_, table, top_config_[agent], [&](const AgentState& next) {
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
  if (!macro_) {
    const auto commit = static_cast<std::size_t>(depth == 0 ? root_commit_steps() : 1);
    edge.resize(std::min(edge.size(), commit));
  }
  return true;
}

int Search::root_commit_steps() {
  if (far_commit_steps_ <= 0) return commit_steps_;
  const double away_share = static_cast<double>(agents_away(top_)) / std::max(n_, 1);
  if (away_share <= options_->params.lacam.far_commit_share) return commit_steps_;
  ++far_commits_;
  return far_commit_steps_;
}

std::vector<Config> Search::backtrack(std::int32_t id) const {
  std::vector<Config> plan;
  Config q;
  for (std::int32_t k = id; k >= 0;) {
    unpack(packed(k), q);
    plan.push_back(q);
    // After the first solution LaCAM* may have rewired the node to a cheaper parent.
    const HighNode& node = nodes_[k];
    const StarGraph::Edge tree{node.parent, k, 0, node.edge_begin, node.edge_count};
    const StarGraph::Edge& link = after_first_ ? star_.parent(k) : tree;
    for (std::uint32_t t = link.edge_count; t-- > 0;) {
      unpack(edges_.data() + static_cast<std::size_t>(link.edge_begin + t) * n_, q);
      plan.push_back(q);
    }
    k = link.from;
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
  const int committed = macro_ ? generator_.horizon() : std::min(commit_steps_, generator_.horizon());
  result.stats.set("commit_steps", static_cast<long long>(committed));
  result.stats.set("far_commit_steps", static_cast<long long>(macro_ ? 0 : far_commit_steps_));
  result.stats.set("far_commits", far_commits_);
  result.stats.set("hl_nodes", static_cast<long long>(nodes_.size()));
  result.stats.set("ll_nodes", low_nodes_);
  result.stats.set("generator_calls", g.calls + checks_);
  result.stats.set("generator_failures", g.failures + check_failures_);
  result.stats.set("pibt_calls", g.pibt_calls);
  result.stats.set("restarts", restarts_);
  result.stats.set("candidate_enumerations", generator_.candidate_enumerations());
  result.stats.set("best_first_calls", g.best_first_calls);
  result.stats.set("best_first_nodes", g.best_first_nodes);
  result.stats.set("best_first_switched_at", g.best_first_switched_at);
  if (endgame_) {
    const EndgameStats& e = endgame_->stats();
    result.stats.set("endgame_attempts", e.attempts);
    result.stats.set("endgame_sub_agents", e.sub_agents);
    result.stats.set("endgame_pibt_calls", e.pibt_calls);
    result.stats.set("endgame_iterations", e.iterations);
    result.stats.set("endgame_by_lacam", e.by_lacam);
    result.stats.set("endgame_agents", static_cast<long long>(e.solved_agents));
    result.stats.set("endgame_ms", e.ms);
  }
  return result;
}

Result Search::run() {
  if (auto done = begin()) return std::move(*done);
  return std::move(*advance(std::numeric_limits<long long>::max()));
}

std::optional<Result> Search::begin() {
  if (!generator_.ready()) return finish(SolveStatus::kTimeout, {});  // stopped at the deadline
  if (own_setup_) {
    progress_.note("distance tables of " + std::to_string(n_) + " agents ...");
    if (const auto stop = setup_.prepare()) return finish(*stop, {});
    progress_.note("distance tables ready");
  }
  add_node({instance_->starts}, -1);
  return std::nullopt;
}

std::optional<Result> Search::advance(long long until) {
  while (!open_.empty()) {
    if (race_ != nullptr && race_->lns2_won()) return adopt(race_->take_lns2_plan(), race_->lns2_ms());
    if (options_->deadline.expired() || out_of_work()) return finish(SolveStatus::kTimeout, {});
    if (pibt_calls() >= until) return std::nullopt;
    const std::int32_t id = open_.back();
    if (is_goal(id)) return solved(id);
    step(id);
    try_endgame();
    if (progress_.due()) progress_.print(snapshot());
  }
  return finish(SolveStatus::kUnsolvable, {});
}

// One high-level iteration on node `id` (the top of the stack).
void Search::step(std::int32_t id) {
  HighNode& node = nodes_[id];
  if (node.exhausted()) {
    open_.pop_back();  // a duplicate entry (restart) pops at once
    std::deque<LowNode>().swap(node.tree);
    node.tree_head = 0;
    node.priorities = {};
    return;
  }
  const std::size_t low = node.tree_head++;
  load_top(id);
  const int depth = collect_constraints(id, low);
  expand_low(id, low, depth);
  std::vector<Config>& edge = edge_scratch_;
  const bool created = successor(depth, edge) && add_node(edge, id) >= 0;
  watch_progress(created ? static_cast<std::int32_t>(nodes_.size()) - 1 : -1);
}

}  // namespace detail

Result solve(const Instance& instance, const SolveOptions& options) {
  auto search = std::make_unique<detail::Search>(instance, options);
  Result result;
  if (portfolio_applies(instance, options)) {
    FirstPlanRace race(options);
    search->set_race(&race);
    result = race.run(instance, [&search] { return search->run(); });
  } else if (parallel_searches_allowed(options)) {
    result = run_parallel_searches(instance, options, *search);
  } else {
    result = search->run();
  }
  // The explored configurations and the generator's caches can be hundreds
  // of MB: freed off the critical path, so the result is not held up (SPEC 7).
  release_in_background(std::move(search));
  return result;
}

}  // namespace mawpf::lacam
