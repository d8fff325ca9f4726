// Prioritized Planning for MAWPF (paper, "Prioritized Planning (PP)"): agents
// are planned one by one with space-time A* against a reservation table of the
// agents planned before them; each path is committed with its goal-hold.
#include "mawpf/solvers/pp.hpp"

#include <random>
#include <string>

#include "mawpf/search/reservation_table.hpp"
#include "mawpf/search/space_time_astar.hpp"
#include "mawpf/util/shuffle.hpp"
#include "solvers/solver_setup.hpp"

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

}  // namespace

Result solve(const Instance& instance, const SolveOptions& options) {
  SolverSetup setup(instance, options);
  if (const auto stop = setup.prepare()) return setup.make_result(*stop);
  Result result = setup.make_result(SolveStatus::kFailed);
  DistanceTables& tables = setup.tables();
  std::vector<int> order = setup.default_order();
  std::mt19937_64 rng(options.seed);
  ReservationTable table(*instance.model);
  std::int64_t expansions = 0;
  int restarts = 0;
  Attempt attempt;
  for (;;) {
    attempt = plan_in_order(instance, tables, order, table, options.deadline, expansions);
    if (attempt.status == AStarStatus::kFound || attempt.status == AStarStatus::kTimeout) break;
    if (options.logs(2)) {
      options.log("pp: attempt " + std::to_string(restarts) + " failed at agent " +
                  std::to_string(attempt.failed_agent));
    }
    if (!options.params.pp.restarts || options.deadline.expired()) break;
    portable_shuffle(order, rng);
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
