// Prioritized Planning for MAWPF (paper, "Prioritized Planning (PP)"): agents
// are planned one by one with space-time A* against a reservation table of the
// agents planned before them; each path is committed with its goal-hold.
#include "mawpf/solvers/pp.hpp"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <optional>
#include <random>

#include "mawpf/search/distance_table.hpp"
#include "mawpf/search/reservation_table.hpp"
#include "mawpf/search/space_time_astar.hpp"

namespace mawpf::pp {
namespace {

struct Attempt {
  AStarStatus status = AStarStatus::kFound;  // kFound when every agent got a path
  int failed_agent = -1;
  std::vector<Path> paths;  // per agent index
};

// Plans all agents in `order` against one fresh reservation table.
Attempt plan_in_order(const Instance& instance, DistanceTables& tables,
                      const std::vector<int>& order, ReservationTable& table,
                      const Deadline& deadline, std::int64_t& expansions) {
  Attempt attempt;
  attempt.paths.assign(instance.num_agents(), {});
  table.clear();
  for (int agent : order) {
    AStarResult r = space_time_astar(*instance.model, tables.agent(agent), table, agent,
                                     instance.starts[agent], deadline);
    expansions += r.expansions;
    if (r.status != AStarStatus::kFound) {
      attempt.status = r.status;
      attempt.failed_agent = agent;
      return attempt;
    }
    table.reserve_path(agent, r.path);
    attempt.paths[agent] = std::move(r.path);
  }
  return attempt;
}

// Q_0..Q_k with k the longest path; agents that arrived earlier stay at their goals.
std::vector<Config> joint_plan(const std::vector<Path>& paths) {
  std::size_t length = 1;
  for (const Path& p : paths) length = std::max(length, p.size());
  std::vector<Config> plan(length, Config(paths.size()));
  for (std::size_t i = 0; i < paths.size(); ++i) {
    for (std::size_t t = 0; t < length; ++t) plan[t][i] = paths[i][std::min(t, paths[i].size() - 1)];
  }
  return plan;
}

// Decreasing c*_i, ties by lower index (documented in solver_params.hpp):
// long trips first, as they have the fewest detours to spare.
std::vector<int> default_order(const std::vector<int>& lengths) {
  std::vector<int> order(lengths.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return lengths[a] > lengths[b]; });
  return order;
}

// Fisher-Yates with the raw generator output, so that a seed gives the same
// order with every standard library (std::shuffle's algorithm is unspecified).
void shuffle_order(std::vector<int>& order, std::mt19937_64& rng) {
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng() % i]);
}

// c*_i of every agent, one table at a time with a deadline check in between:
// on big maps each backward search costs about a millisecond. Returns the
// status to stop with when that fails (timeout, or a goal out of reach).
std::optional<SolveStatus> start_lengths(const Instance& instance, DistanceTables& tables,
                                         const Deadline& deadline, std::vector<int>& lengths) {
  for (int i = 0; i < instance.num_agents(); ++i) {
    const auto length = tables.agent(i).get_within(instance.starts[i], deadline);
    if (!length || deadline.expired()) return SolveStatus::kTimeout;
    lengths.push_back(*length);
    // No single-agent path means no solution at all.
    if (lengths.back() == DistanceTable::kUnreachable) return SolveStatus::kUnsolvable;
  }
  return std::nullopt;
}

}  // namespace

Result solve(const Instance& instance, const SolveOptions& options) {
  Result result;
  DistanceTables tables(instance);
  std::vector<int> lengths;
  if (const auto stop = start_lengths(instance, tables, options.deadline, lengths)) {
    result.status = *stop;
    return result;
  }
  result.stats.set("soc_lb", std::accumulate(lengths.begin(), lengths.end(), 0LL));
  std::vector<int> order = default_order(lengths);
  std::mt19937_64 rng(options.seed);
  ReservationTable table(*instance.model);
  std::int64_t expansions = 0;
  int restarts = 0;
  Attempt attempt;
  for (;;) {
    attempt = plan_in_order(instance, tables, order, table, options.deadline, expansions);
    if (attempt.status == AStarStatus::kFound || attempt.status == AStarStatus::kTimeout) break;
    if (options.verbosity >= 2) {
      std::fprintf(stderr, "pp: attempt %d failed at agent %d\n", restarts, attempt.failed_agent);
    }
    if (!options.params.pp.restarts || options.deadline.expired()) break;
    shuffle_order(order, rng);
    ++restarts;
  }
  result.stats.set("pp_restarts", static_cast<long long>(restarts));
  result.stats.set("astar_expansions", static_cast<long long>(expansions));
  if (attempt.status == AStarStatus::kFound) {
    result.plan = joint_plan(attempt.paths);
    result.status = SolveStatus::kSolved;
  } else if (attempt.status == AStarStatus::kTimeout || options.deadline.expired()) {
    result.status = SolveStatus::kTimeout;
  } else {
    result.status = SolveStatus::kFailed;
    result.stats.set("pp_failed_agent", static_cast<long long>(attempt.failed_agent));
  }
  return result;
}

}  // namespace mawpf::pp
