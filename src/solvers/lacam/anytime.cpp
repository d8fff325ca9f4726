#include "solvers/lacam/anytime.hpp"

#include <algorithm>
#include <numeric>
#include <optional>
#include <string>

#include "solvers/lacam/refiner.hpp"
#include "solvers/lacam/second_refiner.hpp"

namespace mawpf::lacam {

namespace {
bool refine_done_or_absent(const std::optional<Refiner>& refiner) {
  return !refiner || refiner->optimal();
}
}  // namespace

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
  std::optional<DistanceTables> exact_tables;  // the refiner's own (TableParams::refine_exact_work)
  std::optional<Refiner> refiner;
  if (use_refine) {
    DistanceTables* refine_tables = &tables;
    const std::size_t work = instance.model->num_states() * static_cast<std::size_t>(instance.num_agents());
    if (tables.exact_radius() > 0 && work <= options.params.tables.refine_exact_work) {
      exact_tables.emplace(instance, 0);
      exact_tables->warm_up(std::max(1, options.threads), deadline);
      refine_tables = &*exact_tables;
    }
    // A warm-up cut short by the deadline leaves tables unfinished, and the
    // refiner reads every agent's c*_i when it is made: past the deadline.
    if (!deadline.expired()) {
      refiner.emplace(instance, *refine_tables, params, options.seed);
      refiner->load(plan);
    }
  }
  long long rounds = 0, star_rounds = 0, star_improvements = 0;
  bool star_done = !use_star;
  // Bounded by the clock, LaCAM* gets star_share of the time (its high-level
  // iterations cost far more than a refinement iteration); bounded by rounds,
  // every round runs both, so that the run is reproducible.
  const bool by_time = params.anytime_iterations <= 0;
  double star_ms = 0, refine_ms = 0;
  // The best SoC at every kExpansionMark refinement expansions: a curve over
  // work instead of time, for comparisons on a loaded machine.
  constexpr std::int64_t kExpansionMark = 5'000'000;
  std::int64_t next_mark = kExpansionMark;
  std::string work_curve;
  // One round: star_quantum LaCAM* iterations when it is LaCAM*'s turn, then
  // one refinement iteration; false when both have nothing left to do.
  auto round = [&] {
    const bool star_turn = !by_time || refine_done_or_absent(refiner) ||
                           star_ms <= params.star_share * (star_ms + refine_ms);
    if (!star_done && star_turn) {
      const double t0 = deadline.elapsed_ms();
      ++star_rounds;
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
      star_ms += deadline.elapsed_ms() - t0;
    }
    if (!refine_done_or_absent(refiner)) {
      const double t0 = deadline.elapsed_ms();
      if (refiner->step(deadline) && refiner->soc() < best) {
        best = refiner->soc();
        sample();
      }
      refine_ms += deadline.elapsed_ms() - t0;
      for (; refiner->expansions() >= next_mark; next_mark += kExpansionMark) {
        work_curve += (work_curve.empty() ? "" : ";") + std::to_string(next_mark / 1'000'000) +
                      "M:" + std::to_string(std::min(best, refiner->soc()));
      }
    }
    ++rounds;
    return !(star_done && refine_done_or_absent(refiner));
  };
  // With a second refiner: epochs, after each the worse refiner takes the
  // better one's plan. Without: one epoch up to the deadline (as before).
  std::optional<SecondRefiner> second;
  if (refiner && second_refiner_applies(instance, options)) {
    second.emplace(instance, params, options.seed ^ 0x7365636f6e643221ULL);
    second->adopt(plan);
  }
  long long exchanges = 0, merged = 0;
  bool more = true;
  while (more && !deadline.expired() && (by_time || rounds < params.anytime_iterations)) {
    const Deadline epoch_end = second ? deadline.sooner(params.refine_epoch_ms) : deadline;
    if (second) second->start(epoch_end);
    while (more && !epoch_end.expired() && (by_time || rounds < params.anytime_iterations)) {
      more = round();
    }
    if (!second) continue;
    second->join();
    if (!second->ready() || second->failed()) continue;
    // The better plan, with the other one's cheaper paths merged in where they
    // fit (the two refiners improve different parts of it), for both.
    if (second->soc() < refiner->soc()) {
      const std::vector<Config> own = refiner->plan();
      refiner->load(second->plan());
      merged += refiner->merge(own);
      ++exchanges;
      more = true;
    } else {
      merged += refiner->merge(second->plan());
    }
    second->adopt(refiner->plan());
    if (refiner->soc() < best) {
      best = refiner->soc();
      sample();
    }
  }
  if (refiner && refiner->soc() <= best) plan = refiner->plan();
  stats.set("soc_over_time", curve);
  stats.set("anytime_rounds", rounds);
  stats.set("star_rounds", star_rounds);
  stats.set("star_improvements", star_improvements);
  if (refiner) {
    stats.set("refine_iterations", refiner->iterations());
    stats.set("refine_improvements", refiner->improvements());
    stats.set("refine_worsenings", refiner->worsenings());
    stats.set("refine_unchanged", refiner->unchanged());
    stats.set("refine_expansions", static_cast<long long>(refiner->expansions()));
    stats.set("refine_wasted_expansions", static_cast<long long>(refiner->wasted_expansions()));
    stats.set("refine_weights", refiner->weights());
    stats.set("soc_over_expansions", work_curve);
  }
  if (second) {
    const Refiner* r2 = second->refiner();
    stats.set("refine2_iterations", r2 != nullptr ? r2->iterations() : 0LL);
    stats.set("refine2_improvements", r2 != nullptr ? r2->improvements() : 0LL);
    stats.set("refine_exchanges", exchanges);
    stats.set("refine_merged_soc", merged);
    if (second->failed()) stats.set("refine2_error", std::string("stopped by an exception"));
  }
}

}  // namespace mawpf::lacam
