// The rolling-horizon PIBT solver (generate L configurations, commit Q_1) and
// the dynamic priorities that it and LaCAM give the generator.
#include <cmath>

#include "solvers/pibt/pibt_generator.hpp"
#include "solvers/solver_setup.hpp"

namespace mawpf::pibt {

std::vector<float> initial_priorities(const Instance& instance, DistanceTables& dist) {
  const int n = instance.num_agents();
  std::vector<int> d(n);
  int max_d = 0;
  for (int i = 0; i < n; ++i) {
    d[i] = dist.get(i, instance.starts[i]);
    if (d[i] != DistanceTable::kUnreachable) max_d = std::max(max_d, d[i]);
  }
  std::vector<float> priorities(n);
  for (int i = 0; i < n; ++i) {
    const int di = std::min(d[i], max_d);
    priorities[i] = static_cast<float>(di) / static_cast<float>(max_d + 1);
  }
  return priorities;
}

void update_priorities(const Config& q, const Config& goals, std::vector<float>& priorities) {
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (q[i] != goals[i]) {
      priorities[i] += 1.0f;
    } else {
      priorities[i] -= std::floor(priorities[i]);
    }
  }
}

Result solve(const Instance& instance, const SolveOptions& options) {
  SolverSetup setup(instance, options);
  if (const auto stop = setup.prepare()) return setup.make_result(*stop);
  DistanceTables& dist = setup.tables();
  Generator generator(instance, dist, push_limit_for(options.params.pibt, false), options.seed, &options.deadline);
  if (!generator.ready()) return setup.make_result(SolveStatus::kTimeout);  // stopped at the deadline
  Result result = setup.make_result(SolveStatus::kFailed);
  std::vector<float> priorities = initial_priorities(instance, dist);
  std::vector<Config> plan{instance.starts};
  std::vector<Config> out;
  SolveStatus status = SolveStatus::kSolved;
  while (plan.back() != instance.goals) {
    if (options.deadline.expired()) {
      status = SolveStatus::kTimeout;
      break;
    }
    if (static_cast<long long>(plan.size()) > options.params.pibt.max_steps) {
      status = SolveStatus::kFailed;
      break;
    }
    const std::vector<int> order = priority_order(priorities);
    if (!generator.generate(plan.back(), order, {}, out, options.deadline)) {
      status = options.deadline.expired() ? SolveStatus::kTimeout : SolveStatus::kFailed;
      break;
    }
    plan.push_back(out[0]);
    update_priorities(plan.back(), instance.goals, priorities);
  }
  result.status = status;
  result.stats.set("horizon", static_cast<long long>(generator.horizon()));
  result.stats.set("steps", static_cast<long long>(plan.size()) - 1);
  result.stats.set("generator_calls", generator.stats().calls);
  result.stats.set("generator_failures", generator.stats().failures);
  result.stats.set("pibt_calls", generator.stats().pibt_calls);
  result.stats.set("best_first_calls", generator.stats().best_first_calls);
  result.stats.set("best_first_switched_at", generator.stats().best_first_switched_at);
  if (status == SolveStatus::kSolved) result.plan = std::move(plan);
  return result;
}

}  // namespace mawpf::pibt
