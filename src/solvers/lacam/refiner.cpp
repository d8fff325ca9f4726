#include "solvers/lacam/refiner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mawpf/search/space_time_astar.hpp"
#include "mawpf/solvers/solver.hpp"
#include "mawpf/util/shuffle.hpp"
#include "solvers/lacam/blockers.hpp"
#include "solvers/solver_setup.hpp"

namespace mawpf::lacam {

namespace {

std::vector<NeighborhoodKind> refinement_kinds(bool blockers) {
  std::vector<NeighborhoodKind> kinds = {NeighborhoodKind::kRandomWalk, NeighborhoodKind::kGoal,
                                         NeighborhoodKind::kIntersection,
                                         NeighborhoodKind::kRandom};
  if (blockers) kinds.push_back(NeighborhoodKind::kBlockers);
  return kinds;
}

}  // namespace

Refiner::Refiner(const Instance& instance, DistanceTables& tables, const LacamParams& params,
                 std::uint64_t seed, const std::vector<int>* distances)
    : instance_(instance),
      tables_(tables),
      n_(instance.num_agents()),
      base_size_(std::max(1, std::min(params.refine_neighbor_size, instance.num_agents()))),
      size_(base_size_),
      size_gain_(std::max(1, params.refine_size_levels), 1.0),
      size_work_(std::max(1, params.refine_size_levels), 1000.0),
      max_expansions_(params.refine_max_expansions),
      slack_(params.refine_slack < 0 ? 1 << 20 : params.refine_slack),
      weight_(params.refine_weight),
      wait_jumps_(params.refine_wait_jumps),
      cap_growth_(std::max(1, params.refine_cap_growth)),
      anneal_(std::max(0.0, params.refine_anneal)),
      repeat_seed_(params.refine_repeat_seed),
      skip_unchanged_(params.refine_skip_unchanged),
      blockers_max_(params.refine_blockers_max),
      table_(*instance.model),
      pool_(*instance.model, instance.num_agents()),
      graph_(instance.num_agents()),
      rng_(seed ^ 0x726566696e657221ULL),
      selector_(refinement_kinds(params.refine_blockers), params.refine_reaction,
                params.refine_decay),
      tabu_(instance.num_agents(), 0),
      capped_(instance.num_agents(), 0) {
  selector_.set_min_share(params.refine_kind_share);
  if (distances != nullptr) {
    distances_ = *distances;
  } else {
    for (int i = 0; i < n_; ++i) distances_.push_back(tables_.get(i, instance.starts[i]));
  }
}

void Refiner::commit(int agent, Path path) {
  table_.reserve_path(agent, path);
  pool_.set_path(agent, std::move(path));
}

Path Refiner::path_of(const std::vector<Config>& plan, int agent, int cost) {
  Path path;
  for (int t = 0; t <= cost; ++t) path.push_back(plan[t][agent]);
  return path;
}

void Refiner::load(const std::vector<Config>& plan) {
  table_.clear();
  costs_ = agent_costs(plan, instance_.goals);
  soc_ = 0;
  for (int i = 0; i < n_; ++i) {
    soc_ += costs_[i];
    commit(i, path_of(plan, i, costs_[i]));
  }
  best_soc_ = soc_;
  at_best_ = true;
  best_paths_.clear();
  optimal_ = false;
}

std::size_t Refiner::plan_steps() const {
  const std::vector<Path>& paths = at_best_ ? pool_.paths() : best_paths_;
  std::size_t length = 1;
  for (const Path& p : paths) length = std::max(length, p.size());
  return length;
}

std::vector<Config> Refiner::plan() const {
  const std::vector<Path>& paths = at_best_ ? pool_.paths() : best_paths_;
  const std::size_t length = plan_steps();
  std::vector<Config> out(length, Config(n_));
  for (int i = 0; i < n_; ++i) {
    const Path& p = paths[i];
    for (std::size_t t = 0; t < length; ++t) out[t][i] = p[std::min(t, p.size() - 1)];
  }
  return out;
}

// Replaces the paths of `agents` by `paths` when each fits after the ones
// before it and their cost is lower; else leaves everything as it was.
bool Refiner::try_paths(const std::vector<int>& agents, const std::vector<Path>& paths) {
  long long old_cost = 0, new_cost = 0;
  std::vector<Path> old_paths;
  for (int a : agents) {
    old_cost += costs_[a];
    old_paths.push_back(pool_.take_path(a));
    table_.remove_path(a, old_paths.back());
  }
  std::size_t placed = 0;
  for (; placed < agents.size() && table_.path_fits(agents[placed], paths[placed]); ++placed) {
    new_cost += path_cost(paths[placed]);
    commit(agents[placed], paths[placed]);
  }
  const bool better = placed == agents.size() && new_cost < old_cost;
  for (std::size_t k = 0; k < agents.size(); ++k) {
    const int a = agents[k];
    if (!better) {
      if (k < placed) table_.remove_path(a, pool_.take_path(a));
      commit(a, std::move(old_paths[k]));
    }
    costs_[a] = path_cost(pool_.path(a));
  }
  if (better) soc_ += new_cost - old_cost;
  return better;
}

long long Refiner::merge(const std::vector<Config>& other) {
  if (!at_best_) load(plan());
  const std::vector<int> other_costs = agent_costs(other, instance_.goals);
  std::vector<Path> paths(n_);
  std::vector<int> differing, cheaper;
  for (int i = 0; i < n_; ++i) {
    paths[i] = path_of(other, i, other_costs[i]);
    if (paths[i] == pool_.path(i)) continue;
    differing.push_back(i);
    if (other_costs[i] < costs_[i]) cheaper.push_back(i);
  }
  // Largest gains first.
  std::stable_sort(cheaper.begin(), cheaper.end(), [&](int a, int b) {
    return costs_[a] - other_costs[a] > costs_[b] - other_costs[b];
  });
  const long long before = soc_;
  std::vector<char> taken(n_, 0);
  for (int x : cheaper) {
    if (taken[x]) continue;
    if (try_paths({x}, {paths[x]})) {
      taken[x] = 1;
      continue;
    }
    for (int y : differing) {
      if (y == x || taken[y]) continue;
      if (try_paths({x, y}, {paths[x], paths[y]})) {
        taken[x] = taken[y] = 1;
        break;
      }
    }
  }
  best_soc_ = soc_;
  optimal_ = false;
  return before - soc_;
}

// The most delayed agent (c_i - c*_i) that was not a seed since the last
// reset; -1 when no agent is delayed. A seed delayed by thousands of steps
// whose neighbourhood hit the expansion cap is taken again at once, while its
// cap still grows: otherwise it waits for every other delayed agent's turn
// (long iterations on such plans) before the bigger cap is tried.
int Refiner::pick_delayed_agent() {
  // A seed that just gained may gain again with other partners.
  if (repeat_seed_ && gained_ && seed_ >= 0 && costs_[seed_] > distances_[seed_]) return seed_;
  if (seed_ >= 0 && capped_[seed_] > 0 && capped_[seed_] <= kCapGrowthSteps &&
      costs_[seed_] - distances_[seed_] >= kHugeDelay) {
    return seed_;
  }
  const auto delay = [&](int a) { return costs_[a] - distances_[a]; };
  if (seed_parity_ >= 0) {
    const int own = pick_most_delayed(
        [&](int a) { return a % 2 == seed_parity_ ? delay(a) : 0; }, tabu_);
    if (own >= 0) return own;
  }
  return pick_most_delayed(delay, tabu_);
}

std::vector<int> Refiner::neighborhood(NeighborhoodKind kind, const Deadline& deadline) {
  const NeighborhoodContext ctx{*instance_.model, pool_, graph_, rng_, size_};
  const int seed = pick_delayed_agent();
  seed_ = seed;
  seed_new_path_.clear();
  if (seed < 0) return {};
  if (kind == NeighborhoodKind::kBlockers) {
    const BlockersQuery query{seed, costs_[seed], std::max(size_, blockers_max_), max_expansions_};
    Blockers found = find_blockers(*instance_.model, tables_.agent(seed), table_, pool_,
                                   instance_.starts[seed], query, deadline);
    expansions_ += found.expansions;
    if (!found.members.empty()) {
      seed_new_path_ = std::move(found.seed_path);
      return found.members;
    }
    // None within the cap, or too many in the way: a random walk's instead.
    ++blockers_fallbacks_;
  }
  if (kind == NeighborhoodKind::kRandom) return random_neighborhood(ctx, seed);
  if (kind == NeighborhoodKind::kIntersection) return intersection_neighborhood(ctx, seed);
  if (kind == NeighborhoodKind::kGoal) return late_crossers(seed);
  // Walk only where a path cheaper than the agent's current one could go.
  const WalkFilter cheaper = [this](int agent, const AgentState& next, int t_next) {
    const int h = tables_.get(agent, next);
    return h != DistanceTable::kUnreachable && t_next + h < costs_[agent];
  };
  return random_walk_neighborhood(ctx, seed, cheaper);
}

// `seed` and the agents that sweep its goal cell at or after t = c*_seed, latest
// first, at most kMaxGoalNeighborhood in all: while they cross it, the seed
// cannot hold its goal (its cost is at least the hold time), so they are
// replanned with it, after it, around its goal.
std::vector<int> Refiner::late_crossers(int seed) {
  const int goal = instance_.goals[seed].cell;
  std::vector<std::pair<int, int>> late;  // (-last visit, agent)
  for (int j : pool_.agents_on_cell(goal)) {
    const Path& p = pool_.path(j);
    if (j == seed) continue;
    int last = -1;
    for (int t = static_cast<int>(p.size()) - 1; t >= distances_[seed] && last < 0; --t) {
      if (p[t].cell == goal) last = t;
      if (t > 0) {
        instance_.model->for_each_swept_cell(p[t - 1].cell, p[t].cell, [&](int c) {
          if (c == goal && last < 0) last = t - 1;
        });
      }
    }
    if (last >= distances_[seed]) late.emplace_back(-last, j);
  }
  std::sort(late.begin(), late.end());
  std::vector<int> members = {seed};
  for (const auto& [minus_last, j] : late) {
    if (static_cast<int>(members.size()) >= std::max(size_, kMaxGoalNeighborhood)) break;
    members.push_back(j);
  }
  std::sort(members.begin(), members.end());
  return members;
}

// Plans `order` one by one against the table (committing each path found);
// false when an agent finds no path within the cost left. `new_soc` is the
// sum of the new costs.
bool Refiner::replan(const std::vector<int>& order, long long old_soc, const Deadline& deadline,
                     long long& new_soc) {
  // The agents still to plan need at least their c*: each search gets the
  // cost that is left for it, so hopeless neighbourhoods fail fast.
  new_soc = 0;
  long long rest = 0;
  for (int a : order) rest += distances_[a];
  for (int a : order) {
    rest -= distances_[a];
    const long long budget = std::min<long long>(old_soc - new_soc - rest, costs_[a] + slack_);
    if (budget < distances_[a]) return false;
    // A blockers neighbourhood: the seed takes the path that named them.
    if (a == seed_ && !seed_new_path_.empty() && path_cost(seed_new_path_) <= budget &&
        table_.path_fits(a, seed_new_path_)) {
      new_soc += path_cost(seed_new_path_);
      commit(a, seed_new_path_);
      continue;
    }
    // The cap grows 4-fold each time a neighbourhood of this seed hit it, up
    // to cap_growth_ times, and resets when one ends within it: some
    // improvements need a long detour (two agents whose goals block each
    // other's corridor), far beyond the usual cap.
    const std::int64_t factor =
        std::min<std::int64_t>(cap_growth_, std::int64_t{1} << (2 * std::min(capped_[seed_], 10)));
    const AStarLimits limits{static_cast<int>(budget), max_expansions_ * factor, weight_,
                             wait_jumps_};
    AStarResult r = space_time_astar(*instance_.model, tables_.agent(a), table_, a,
                                     instance_.starts[a], deadline, limits, &workspace_);
    expansions_ += r.expansions;
    if (max_expansions_ > 0 && r.expansions >= limits.max_expansions) hit_cap_ = true;
    if (r.status != AStarStatus::kFound) return false;
    // The seed back on its old path: the others see the same plan as before,
    // so only the others' size-1 moves are left (0.6% of such iterations
    // gained, against 11.5% of the rest: empty-32-32, 200 agents, seed 1).
    if (skip_unchanged_ && a == seed_ && a == order.front() && seed_old_path_ != nullptr &&
        r.path == *seed_old_path_) {
      ++unchanged_;
      return false;
    }
    new_soc += path_cost(r.path);
    commit(a, std::move(r.path));
  }
  return true;
}

// How much SoC may grow in this iteration: floor of an exponential variate
// with mean anneal_ (0 when off). Accepting an occasional small loss lets the
// search cross the plateaus where every 2-agent move only keeps SoC.
long long Refiner::allowed_increase() {
  if (anneal_ <= 0) return 0;
  const double u = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;  // in (0, 1)
  return static_cast<long long>(-anneal_ * std::log(u));
}

// Before the current plan gets worse than the best: keep the best aside (the
// current paths, with the neighbourhood's old ones).
void Refiner::keep_best(const std::vector<int>& agents, const std::vector<Path>& old_paths) {
  if (!at_best_) return;
  best_paths_ = pool_.paths();
  for (std::size_t k = 0; k < agents.size(); ++k) best_paths_[agents[k]] = old_paths[k];
  at_best_ = false;
}

// Keeps the new paths (accept) or restores the old ones, and updates the
// costs, the current SoC, the adaptive weights and the counters.
void Refiner::settle(NeighborhoodKind kind, const std::vector<int>& agents,
                     std::vector<Path>& old_paths, bool accept, long long old_soc,
                     long long new_soc, std::int64_t work) {
  if (!accept) wasted_expansions_ += work;
  if (accept && new_soc > old_soc) {
    keep_best(agents, old_paths);
    ++worsenings_;
  }
  for (std::size_t k = 0; k < agents.size(); ++k) {
    const int a = agents[k];
    if (!accept) {
      if (pool_.has_path(a)) table_.remove_path(a, pool_.take_path(a));
      commit(a, std::move(old_paths[k]));
    }
    costs_[a] = path_cost(pool_.path(a));
  }
  if (accept) soc_ += new_soc - old_soc;
  gained_ = accept && new_soc < old_soc;
  selector_.update(accept ? static_cast<double>(std::max(0LL, old_soc - new_soc)) : 0.0,
                   static_cast<int>(agents.size()));
  update_size_weight(accept ? old_soc - new_soc : 0, work);
  KindCounts& counts = kind_counts_[static_cast<std::size_t>(kind)];
  ++iterations_;
  ++counts.iterations;
  if (accept && new_soc < old_soc) {
    ++improvements_;
    ++counts.improvements;
    counts.gained += old_soc - new_soc;
  }
}

bool Refiner::step(const Deadline& deadline) {
  if (log_ != nullptr) catch_up();
  const long long best_before = best_soc_;
  size_level_ = choose_size_level();
  size_ = std::min(n_, base_size_ << size_level_);
  const NeighborhoodKind kind = selector_.choose(rng_);
  const std::vector<int> agents = neighborhood(kind, deadline);
  if (agents.empty()) {
    optimal_ = true;
    return false;
  }
  long long old_soc = 0, new_soc = 0;
  std::vector<Path> old_paths;
  for (int a : agents) {
    old_soc += costs_[a];
    Path p = pool_.take_path(a);
    table_.remove_path(a, p);
    old_paths.push_back(std::move(p));
  }
  // The delayed seed first (the others' paths out of its way, it can take its
  // short path), then the rest in a random order.
  std::vector<int> order = agents;
  portable_shuffle(order, rng_);
  std::swap(*std::find(order.begin(), order.end(), seed_), order.front());
  hit_cap_ = false;
  seed_old_path_ = &old_paths[std::find(agents.begin(), agents.end(), seed_) - agents.begin()];
  const std::int64_t expansions_before = expansions_;
  const long long allow = allowed_increase();
  bool complete = replan(order, old_soc + allow, deadline, new_soc);
  // A goal neighbourhood can hinge on the order: an agent whose goal lies
  // behind the seed's (a dead end, a corridor) must arrive first, or the
  // seed's goal-hold shuts it out. So a failed one is tried once reversed.
  if (!(complete && new_soc <= old_soc + allow) && kind == NeighborhoodKind::kGoal &&
      order.size() > 1) {
    for (int a : agents) {
      if (pool_.has_path(a)) table_.remove_path(a, pool_.take_path(a));
    }
    std::reverse(order.begin(), order.end());
    complete = replan(order, old_soc + allow, deadline, new_soc);
  }
  seed_old_path_ = nullptr;
  capped_[seed_] = hit_cap_ ? capped_[seed_] + 1 : 0;
  const bool accept = complete && new_soc <= old_soc + allow;
  settle(kind, agents, old_paths, accept, old_soc, new_soc, expansions_ - expansions_before);
  if (accept && log_ != nullptr && !publish(agents, old_paths)) ++lost_changes_;
  note_soc();
  return best_soc_ < best_before;
}

}  // namespace mawpf::lacam
