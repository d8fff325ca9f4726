#include "solvers/lacam/anytime.hpp"

#include <numeric>
#include <optional>
#include <string>

#include "solvers/lacam/refiner.hpp"

namespace mawpf::lacam {

long long sum_of_costs(const std::vector<Config>& plan, const Config& goals) {
  const std::vector<int> costs = agent_costs(plan, goals);
  return std::accumulate(costs.begin(), costs.end(), 0LL);
}

void improve(const Instance& instance, DistanceTables& tables, const SolveOptions& options,
             double first_ms, const StarPort* star, std::vector<Config>& plan, Stats& stats) {
  const LacamParams& params = options.params.lacam;
  const Deadline& deadline = options.deadline;
  const bool use_star = star != nullptr && params.anytime_mode != AnytimeMode::kRefine;
  const bool use_refine = params.anytime_mode != AnytimeMode::kStar;
  long long best = sum_of_costs(plan, instance.goals);
  stats.set("first_solution_ms", first_ms);
  stats.set("first_solution_soc", best);
  std::string curve = std::to_string(static_cast<long long>(first_ms)) + ":" + std::to_string(best);
  auto sample = [&] {
    curve += ";" + std::to_string(static_cast<long long>(deadline.elapsed_ms())) + ":" +
             std::to_string(best);
  };
  std::optional<Refiner> refiner;
  if (use_refine) {
    refiner.emplace(instance, tables, params, options.seed);
    refiner->load(plan);
  }
  long long rounds = 0, star_improvements = 0;
  bool star_done = !use_star;
  while (!deadline.expired() && (params.anytime_iterations <= 0 || rounds < params.anytime_iterations)) {
    if (!star_done) {
      std::vector<Config> found = star->search(std::max(1, params.star_quantum), best);
      star_done = star->exhausted();
      const long long soc = found.empty() ? best : sum_of_costs(found, instance.goals);
      if (soc < best) {
        best = soc;
        ++star_improvements;
        if (refiner) refiner->load(found);
        plan = std::move(found);
        sample();
      }
    }
    const bool refine_done = !refiner || refiner->optimal();
    if (!refine_done && refiner->step(deadline) && refiner->soc() < best) {
      best = refiner->soc();
      sample();
    }
    ++rounds;
    if (star_done && (!refiner || refiner->optimal())) break;
  }
  if (refiner && refiner->soc() <= best) plan = refiner->plan();
  stats.set("soc_over_time", curve);
  stats.set("anytime_rounds", rounds);
  stats.set("star_improvements", star_improvements);
  if (refiner) {
    stats.set("refine_iterations", refiner->iterations());
    stats.set("refine_improvements", refiner->improvements());
    stats.set("refine_expansions", static_cast<long long>(refiner->expansions()));
    stats.set("refine_weights", refiner->weights());
  }
}

}  // namespace mawpf::lacam
