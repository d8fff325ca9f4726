// LNS2 for MAWPF: soft prioritized planning, then destroy-and-repair on the
// number of colliding pairs, then (optionally) anytime refinement of SoC.
#include "mawpf/solvers/lns2.hpp"

#include <algorithm>
#include <memory>
#include <random>
#include <string>
#include <utility>

#include "mawpf/search/reservation_table.hpp"
#include "mawpf/search/space_time_astar.hpp"
#include "mawpf/util/background_release.hpp"
#include "mawpf/util/shuffle.hpp"
#include "solvers/lns2/collision_graph.hpp"
#include "solvers/lns2/lns_neighborhood.hpp"
#include "solvers/lns2/soft_astar.hpp"
#include "solvers/solver_setup.hpp"

namespace mawpf::lns2 {
namespace {

enum class Outcome : std::uint8_t { kDone, kTimeout };

class Solver {
 public:
  Solver(const Instance& instance, const SolveOptions& options)
      : instance_(instance),
        options_(options),
        params_(options.params.lns2),
        n_(instance.num_agents()),
        setup_(instance, options),
        tables_(setup_.tables()),
        table_(*instance.model),
        pool_(*instance.model, n_),
        graph_(n_),
        rng_(options.seed),
        repair_selector_(repair_kinds(params_.neighborhood), params_.reaction_factor,
                         params_.decay_factor),
        refine_selector_(refine_kinds(params_.neighborhood), params_.reaction_factor,
                         params_.decay_factor) {}

  Result run();

 private:
  const Deadline& deadline() const { return options_.deadline; }
  bool iterations_left() const {
    return params_.max_iterations <= 0 || iterations_ < params_.max_iterations;
  }
  Outcome initial_solution();
  Outcome repair_iteration();
  Outcome refine_iteration(bool& stop);
  // Soft A* for `agent` against the table; `old_path` (if any) stays within the arrival bound.
  SoftAStarResult plan_soft(int agent, const Path* old_path);
  std::vector<int> repair_neighborhood(NeighborhoodKind kind);
  std::vector<int> refine_neighborhood(NeighborhoodKind kind);
  int pick_delayed_agent();
  int edges_touching(const std::vector<int>& agents) const;
  std::vector<Path> destroy(const std::vector<int>& agents);
  void restore(const std::vector<int>& agents, std::vector<Path>& old_paths);
  void commit(int agent, Path path) {
    table_.reserve_path(agent, path);
    pool_.set_path(agent, std::move(path));
  }
  long long soc() const;
  void sample_collisions();
  void write_stats(Result& result) const;
  NeighborhoodContext context() {
    return NeighborhoodContext{*instance_.model, pool_, graph_, rng_, size()};
  }
  int size() const { return std::max(1, std::min(params_.neighbor_size, n_)); }

  const Instance& instance_;
  const SolveOptions& options_;
  const Lns2Params params_;
  const int n_;
  SolverSetup setup_;
  DistanceTables& tables_;
  ReservationTable table_;
  PathPool pool_;
  CollisionGraph graph_;
  std::mt19937_64 rng_;
  AdaptiveSelector repair_selector_, refine_selector_;
  std::vector<int> distances_;  // c*_i (a copy of the setup's)
  std::vector<char> tabu_;      // refine: agents already used as random-walk seeds
  int iterations_ = 0, refine_iterations_ = 0, initial_collisions_ = -1;
  std::int64_t expansions_ = 0;
  double first_solution_ms_ = -1;
  long long first_solution_soc_ = -1;
  std::string collisions_over_time_;
  std::string soc_over_time_;  // refine: "ms:soc;..." at the first solution and each improvement
  long long soc_ = -1;
  void sample_soc() {
    const auto steps = static_cast<std::size_t>(pool_.makespan()) + 1;
    deadline().reserve_for_plan(steps * static_cast<std::size_t>(n_));  // SPEC 7
    if (!soc_over_time_.empty()) soc_over_time_ += ';';
    soc_over_time_ += std::to_string(static_cast<long long>(deadline().elapsed_ms())) + ":" +
                      std::to_string(soc_);
  }
};

// Soft PP in PP's default order (decreasing c*, ties by lower index).
Outcome Solver::initial_solution() {
  for (int agent : setup_.default_order()) {
    SoftAStarResult r = plan_soft(agent, nullptr);
    if (r.status != AStarStatus::kFound) return Outcome::kTimeout;  // kNoPath: excluded by c* < inf
    commit(agent, std::move(r.path));
  }
  graph_ = pool_.build_graph();
  initial_collisions_ = graph_.num_pairs();
  sample_collisions();
  return Outcome::kDone;
}

SoftAStarResult Solver::plan_soft(int agent, const Path* old_path) {
  SoftAStarLimits limits;
  if (params_.horizon_slack >= 0) {
    const int slack = old_path == nullptr && params_.initial_slack >= 0 ? params_.initial_slack
                                                                        : params_.horizon_slack;
    limits.max_arrival = distances_[agent] + slack;
    if (old_path != nullptr) {
      const int old_length = static_cast<int>(old_path->size()) - 1;
      limits.max_arrival =
          std::max(limits.max_arrival, old_length + std::max(0, params_.horizon_growth));
    }
    const std::int64_t budget =
        old_path == nullptr ? params_.initial_wide_budget : params_.repair_wide_budget;
    if (budget > 0) {
      limits.tight_arrival = limits.max_arrival;
      limits.tighten_after = budget;
      limits.max_arrival = -1;
    }
  }
  SoftAStarResult r = soft_space_time_astar(*instance_.model, tables_.agent(agent), table_, agent,
                                            instance_.starts[agent], deadline(), limits);
  expansions_ += r.expansions;
  return r;
}

int Solver::edges_touching(const std::vector<int>& agents) const {
  int inside = 0, total = 0;  // edges with both ends in `agents` are seen twice
  for (int a : agents) {
    for (int b : graph_.neighbors(a)) {
      ++total;
      if (std::binary_search(agents.begin(), agents.end(), b)) ++inside;
    }
  }
  return total - inside / 2;
}

std::vector<Path> Solver::destroy(const std::vector<int>& agents) {
  std::vector<Path> old_paths;
  for (int a : agents) {
    Path p = pool_.take_path(a);
    table_.remove_path(a, p);
    old_paths.push_back(std::move(p));
  }
  return old_paths;
}

void Solver::restore(const std::vector<int>& agents, std::vector<Path>& old_paths) {
  for (std::size_t k = 0; k < agents.size(); ++k) {
    const int a = agents[k];
    if (pool_.has_path(a)) table_.remove_path(a, pool_.take_path(a));
    commit(a, std::move(old_paths[k]));
  }
}

std::vector<int> Solver::repair_neighborhood(NeighborhoodKind kind) {
  const auto ctx = context();
  const WalkFilter alive = [this](int agent, const AgentState& next, int) {
    return tables_.get(agent, next) != DistanceTable::kUnreachable;
  };
  if (kind == NeighborhoodKind::kCollision) return collision_neighborhood(ctx, alive);
  const std::vector<int> colliding = graph_.colliding_agents();
  const int seed = colliding[rng_() % colliding.size()];
  if (kind == NeighborhoodKind::kRandomWalk) return random_walk_neighborhood(ctx, seed, alive);
  return random_neighborhood(ctx, seed);
}

// One destroy-repair step on the colliding pairs: the new paths are kept when
// the number of colliding pairs does not grow.
Outcome Solver::repair_iteration() {
  const NeighborhoodKind kind = repair_selector_.choose(rng_);
  const std::vector<int> agents = repair_neighborhood(kind);
  const int old_pairs = edges_touching(agents);
  std::vector<Path> old_paths = destroy(agents);
  std::vector<int> order = agents;
  portable_shuffle(order, rng_);
  std::vector<std::pair<int, int>> new_pairs;
  bool complete = true, timeout = false;
  for (int a : order) {
    const auto k = std::lower_bound(agents.begin(), agents.end(), a) - agents.begin();
    SoftAStarResult r = plan_soft(a, &old_paths[k]);
    if (r.status != AStarStatus::kFound) {
      complete = false;
      timeout = true;
      break;
    }
    for (int j : pool_.colliding_with(a, r.path)) new_pairs.emplace_back(a, j);
    commit(a, std::move(r.path));
    if (static_cast<int>(new_pairs.size()) > old_pairs) {
      complete = false;  // it can only get worse with more agents
      break;
    }
  }
  const bool accept = complete && static_cast<int>(new_pairs.size()) <= old_pairs;
  if (accept) {
    for (int a : agents) graph_.isolate(a);
    for (const auto& [a, j] : new_pairs) graph_.add_edge(a, j);
  } else {
    restore(agents, old_paths);
  }
  const int gain = accept ? old_pairs - static_cast<int>(new_pairs.size()) : 0;
  repair_selector_.update(gain, static_cast<int>(agents.size()));
  ++iterations_;
  if (gain > 0) sample_collisions();
  if (options_.logs(2)) {
    options_.log("lns2: iteration " + std::to_string(iterations_) + " " + to_string(kind) +
                 " |N|=" + std::to_string(agents.size()) + " pairs " + std::to_string(old_pairs) +
                 " -> " + std::to_string(new_pairs.size()) + (accept ? " accepted" : " rejected") +
                 ", colliding pairs " + std::to_string(graph_.num_pairs()));
  }
  return timeout ? Outcome::kTimeout : Outcome::kDone;
}

// Refine: the agent with the largest delay (c - c*) that was not a seed yet;
// -1 when no agent is delayed (the plan is optimal).
int Solver::pick_delayed_agent() {
  if (tabu_.empty()) tabu_.assign(n_, 0);
  return pick_most_delayed([&](int a) { return path_cost(pool_.path(a)) - distances_[a]; }, tabu_);
}

std::vector<int> Solver::refine_neighborhood(NeighborhoodKind kind) {
  const auto ctx = context();
  if (kind == NeighborhoodKind::kRandom) return random_neighborhood(ctx, -1);
  const int seed = pick_delayed_agent();
  if (seed < 0) return {};
  // Walk only where a path shorter than the agent's current one could go.
  const WalkFilter shorter = [this](int agent, const AgentState& next, int t_next) {
    const int h = tables_.get(agent, next);
    return h != DistanceTable::kUnreachable && t_next + h < path_cost(pool_.path(agent));
  };
  return random_walk_neighborhood(ctx, seed, shorter);
}

// One MAPF-LNS step on SoC with hard constraints (space-time A* of PP): kept
// when every agent got a collision-free path and SoC did not grow.
Outcome Solver::refine_iteration(bool& stop) {
  const NeighborhoodKind kind = refine_selector_.choose(rng_);
  const std::vector<int> agents = refine_neighborhood(kind);
  if (agents.empty()) {
    stop = true;  // only the random walk comes back empty: no agent is delayed, SoC = LB
    return Outcome::kDone;
  }
  long long old_soc = 0, new_soc = 0;
  std::vector<Path> old_paths = destroy(agents);
  for (const Path& p : old_paths) old_soc += path_cost(p);
  std::vector<int> order = agents;
  portable_shuffle(order, rng_);
  bool complete = true, timeout = false;
  for (int a : order) {
    AStarResult r = space_time_astar(*instance_.model, tables_.agent(a), table_, a,
                                     instance_.starts[a], deadline());
    expansions_ += r.expansions;
    timeout = r.status == AStarStatus::kTimeout;
    if (r.status != AStarStatus::kFound) {
      complete = false;
      break;
    }
    new_soc += path_cost(r.path);
    commit(a, std::move(r.path));
    if (new_soc > old_soc) {
      complete = false;
      break;
    }
  }
  const bool accept = complete && new_soc <= old_soc;
  if (!accept) restore(agents, old_paths);
  if (accept && new_soc < old_soc) {
    soc_ += new_soc - old_soc;
    sample_soc();
  }
  refine_selector_.update(accept ? static_cast<double>(old_soc - new_soc) : 0.0,
                          static_cast<int>(agents.size()));
  ++iterations_;
  ++refine_iterations_;
  return timeout ? Outcome::kTimeout : Outcome::kDone;
}

long long Solver::soc() const {
  long long sum = 0;
  for (const Path& p : pool_.paths()) sum += path_cost(p);
  return sum;
}

void Solver::sample_collisions() {
  if (!collisions_over_time_.empty()) collisions_over_time_ += ';';
  collisions_over_time_ += std::to_string(static_cast<long long>(deadline().elapsed_ms())) + ":" +
                           std::to_string(graph_.num_pairs());
}

void Solver::write_stats(Result& result) const {
  result.stats.set("lns_iterations", static_cast<long long>(iterations_));
  result.stats.set("initial_collisions", static_cast<long long>(initial_collisions_));
  result.stats.set("final_collisions",
                   static_cast<long long>(initial_collisions_ < 0 ? -1 : graph_.num_pairs()));
  result.stats.set("collisions_over_time", collisions_over_time_);
  result.stats.set("astar_expansions", static_cast<long long>(expansions_));
  result.stats.set("lns_weights", repair_selector_.describe());
  if (first_solution_ms_ >= 0) {
    result.stats.set("first_solution_ms", first_solution_ms_);
    result.stats.set("first_solution_soc", first_solution_soc_);
  }
  if (params_.refine) {
    result.stats.set("refine_iterations", static_cast<long long>(refine_iterations_));
    result.stats.set("soc_over_time", soc_over_time_);
    result.stats.set("refine_weights", refine_selector_.describe());
  }
}

Result Solver::run() {
  if (const auto stop = setup_.prepare()) return setup_.make_result(*stop);
  distances_ = setup_.start_distances();
  Result result = setup_.make_result(SolveStatus::kFailed);
  Outcome outcome = initial_solution();
  while (outcome == Outcome::kDone && graph_.num_pairs() > 0 && iterations_left() &&
         !deadline().expired()) {
    outcome = repair_iteration();
  }
  const bool solved =
      outcome == Outcome::kDone && initial_collisions_ >= 0 && graph_.num_pairs() == 0;
  if (solved) {
    first_solution_ms_ = deadline().elapsed_ms();
    first_solution_soc_ = soc();
    soc_ = first_solution_soc_;
    sample_soc();
    bool stop = false;
    while (params_.refine && !stop && iterations_left() && !deadline().expired()) {
      if (refine_iteration(stop) == Outcome::kTimeout) break;
    }
    result.plan = joint_plan(pool_.paths());
    result.status = SolveStatus::kSolved;
  } else {
    result.status = deadline().expired() ? SolveStatus::kTimeout : SolveStatus::kFailed;
  }
  write_stats(result);
  if (options_.logs(1)) {
    options_.log("lns2: " + to_string(result.status) + " after " + std::to_string(iterations_) +
                 " iterations, initial pairs " + std::to_string(initial_collisions_) +
                 ", final pairs " + std::to_string(graph_.num_pairs()) + ", weights " +
                 repair_selector_.describe());
  }
  return result;
}

}  // namespace

Result solve(const Instance& instance, const SolveOptions& options) {
  auto solver = std::make_unique<Solver>(instance, options);
  Result result = solver->run();
  release_in_background(std::move(solver));  // freed off the critical path (SPEC 7)
  return result;
}

}  // namespace mawpf::lns2
