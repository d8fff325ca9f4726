#include "solvers/lacam/anytime.hpp"

#include <algorithm>
#include <memory>
#include <numeric>
#include <optional>
#include <string>

#include "mawpf/util/background_release.hpp"
#include "mawpf/util/thread_clock.hpp"
#include "solvers/lacam/refiner.hpp"
#include "solvers/lacam/second_refiner.hpp"
#include "solvers/lacam/table_builder.hpp"

namespace mawpf::lacam {

long long sum_of_costs(const std::vector<Config>& plan, const Config& goals) {
  const std::vector<int> costs = agent_costs(plan, goals);
  return std::accumulate(costs.begin(), costs.end(), 0LL);
}

namespace {

// The anytime phase of one run: the state that improve() carries between
// rounds, epochs and the stats at the end.
class AnytimeLoop {
 public:
  AnytimeLoop(const Instance& instance, DistanceTables& tables, const std::vector<int>& distances,
              const SolveOptions& options, const StarPort* star, std::vector<Config>& plan)
      : instance_(instance),
        distances_(distances),
        options_(options),
        params_(options.params.lacam),
        deadline_(options.deadline),
        star_(star),
        plan_(plan),
        by_time_(params_.anytime_iterations <= 0),
        star_done_(star == nullptr || params_.anytime_mode == AnytimeMode::kRefine),
        best_(sum_of_costs(plan, instance.goals)) {
    if (params_.anytime_mode != AnytimeMode::kStar) make_refiners(tables);
    deadline_.reserve_for_plan(plan_states());
  }

  void run(double first_ms, Stats& stats);
  // The refiner and its exact tables (500 MB at 400 agents on
  // warehouse-20-40-10-2-2) took 13 and 25 ms to free in place, after the
  // deadline and before the result file (SPEC 7): freed on another thread.
  ~AnytimeLoop() {
    second_.reset();  // joins its thread, which reads the plan
    if (builder_) builder_->stop();
    struct Leftovers {
      std::unique_ptr<TableBuilder> builder;  // its thread joined: only tables left
      std::unique_ptr<DistanceTables> tables;
      std::unique_ptr<Refiner> refiner;  // destroyed first: it reads the tables
    };
    if (refiner_ || own_tables_) {
      release_in_background(
          Leftovers{std::move(builder_), std::move(own_tables_), std::move(refiner_)});
    }
  }
  AnytimeLoop(const AnytimeLoop&) = delete;
  AnytimeLoop& operator=(const AnytimeLoop&) = delete;

 private:
  void make_refiners(DistanceTables& tables);
  void start_builder();
  bool rounds_left() const { return by_time_ || rounds_ < params_.anytime_iterations; }
  bool refine_done() const { return !refiner_ || refiner_->optimal(); }
  void sample() {
    deadline_.reserve_for_plan(plan_states());
    curve_ += ';';
    curve_ += std::to_string(static_cast<long long>(deadline_.elapsed_ms()));
    curve_ += ':';
    curve_ += std::to_string(best_);
  }
  // The best plan's size: the refiner's when it holds the best.
  std::size_t plan_states() const {
    const std::size_t steps =
        refiner_ && refiner_->soc() <= best_ ? refiner_->plan_steps() : plan_.size();
    return steps * static_cast<std::size_t>(instance_.num_agents());
  }
  bool round();
  void star_round();
  void refine_round();
  void exchange();
  void take_second_best();
  void pace_second(bool paired, double wall_ms, double cpu_ms);
  void write_stats(Stats& stats) const;

  const Instance& instance_;
  const std::vector<int>& distances_;  // c*_i from the solver setup
  const SolveOptions& options_;
  const LacamParams& params_;
  const Deadline& deadline_;
  const StarPort* star_;
  std::vector<Config>& plan_;
  // Bounded by the clock, LaCAM* gets star_share of the time (its high-level
  // iterations cost far more than a refinement iteration); bounded by
  // rounds, every round runs both, so that the run is reproducible.
  const bool by_time_;
  bool star_done_;
  long long best_;
  std::string curve_;
  // The refiner's own tables (TableParams::refine_exact_work): exact, or with
  // the builder capped ones with a bound beyond, replaced by its exact ones.
  std::unique_ptr<DistanceTables> own_tables_;
  std::unique_ptr<TableBuilder> builder_;  // exact tables from the second core
  std::unique_ptr<Refiner> refiner_;
  std::unique_ptr<ChangeLog> log_;  // the refiners' shared plan (before second_: it outlives it)
  std::optional<SecondRefiner> second_;
  int pause_left_ = 0;           // epochs the second refiner still sits out
  long long paused_epochs_ = 0;  // in all
  long long rounds_ = 0, star_rounds_ = 0, star_improvements_ = 0, exchanges_ = 0, merged_ = 0;
  double star_ms_ = 0, refine_ms_ = 0;
  // The best SoC at every kExpansionMark refinement expansions: a curve over
  // work instead of time, for comparisons on a loaded machine.
  static constexpr std::int64_t kExpansionMark = 5'000'000;
  std::int64_t next_mark_ = kExpansionMark;
  std::string work_curve_;
};

void AnytimeLoop::make_refiners(DistanceTables& tables) {
  DistanceTables* refine_tables = &tables;
  const bool second = second_refiner_applies(instance_, options_);
  if (tables.exact_radius() > 0 &&
      agent_states(instance_) <= options_.params.tables.refine_exact_work) {
    const bool builder = params_.refine_lazy_tables && params_.refine_table_builder &&
                         options_.threads >= 2 && by_time_ && !second;
    if (builder && params_.refine_bound_tables) {
      own_tables_ = std::make_unique<DistanceTables>(instance_, tables.exact_radius(),
                                                       FarEstimate::kLowerBound);
    } else {
      own_tables_ = std::make_unique<DistanceTables>(instance_, 0);
    }
    if (!params_.refine_lazy_tables) {
      own_tables_->warm_up(std::max(1, options_.threads), deadline_);
    } else if (builder) {
      start_builder();
    }
    refine_tables = &*own_tables_;
  }
  // A warm-up cut short by the deadline leaves tables unfinished, which the
  // refiner's first searches would finish past the deadline.
  if (deadline_.expired()) return;
  refiner_ = std::make_unique<Refiner>(instance_, *refine_tables, params_, options_.seed, &distances_);
  refiner_->load(plan_);
  if (second) {
    if (params_.refine_shared) {
      log_ = std::make_unique<ChangeLog>(2);
      refiner_->share(log_.get(), 0);
    }
    second_.emplace(instance_, params_, options_.seed ^ 0x7365636f6e643221ULL, distances_,
                    log_.get());
    second_->adopt(plan_);
  }
}

// The second core builds the exact tables, most delayed agent first (the
// refiner's first seeds), while the refiner starts.
void AnytimeLoop::start_builder() {
  const std::vector<int> costs = agent_costs(plan_, instance_.goals);
  std::vector<int> order(costs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return costs[a] - distances_[a] > costs[b] - distances_[b];
  });
  builder_ = std::make_unique<TableBuilder>(instance_, std::move(order), deadline_);
  TableBuilder* builder = builder_.get();
  DistanceTables::ReadyProbe ready;
  if (params_.refine_bound_tables) ready = [builder](int i) { return builder->ready(i); };
  own_tables_->set_provider([builder](int i) { return builder->take(i); }, std::move(ready));
}

void AnytimeLoop::star_round() {
  const double t0 = deadline_.elapsed_ms();
  ++star_rounds_;
  std::vector<Config> found = star_->search(std::max(1, params_.star_quantum), best_);
  star_done_ = star_->exhausted();
  const long long soc = found.empty() ? best_ : sum_of_costs(found, instance_.goals);
  if (soc < best_) {
    best_ = soc;
    ++star_improvements_;
    if (refiner_) refiner_->replace_plan(found);
    plan_ = std::move(found);
    sample();
  }
  star_ms_ += deadline_.elapsed_ms() - t0;
}

void AnytimeLoop::refine_round() {
  const double t0 = deadline_.elapsed_ms();
  refiner_->step(deadline_);
  if (refiner_->soc() < best_) {  // its own gain or, shared, one of the second refiner's
    best_ = refiner_->soc();
    sample();
  }
  refine_ms_ += deadline_.elapsed_ms() - t0;
  for (; refiner_->expansions() >= next_mark_; next_mark_ += kExpansionMark) {
    if (!work_curve_.empty()) work_curve_ += ';';
    work_curve_ += std::to_string(next_mark_ / 1'000'000);
    work_curve_ += "M:";
    work_curve_ += std::to_string(std::min(best_, refiner_->soc()));
  }
}

// One round: star_quantum LaCAM* iterations when it is LaCAM*'s turn, then
// one refinement iteration; false when both have nothing left to do.
bool AnytimeLoop::round() {
  const bool star_turn =
      !by_time_ || refine_done() || star_ms_ <= params_.star_share * (star_ms_ + refine_ms_);
  if (!star_done_ && star_turn) star_round();
  if (!refine_done()) refine_round();
  ++rounds_;
  return !(star_done_ && refine_done());
}

// After an epoch: the better refiner's plan, with the other one's cheaper
// paths merged in where they fit (the two improve different parts of it),
// for both.
void AnytimeLoop::exchange() {
  second_->join();
  if (!second_->ready() || second_->failed()) return;
  if (second_->soc() < refiner_->soc()) {
    const std::vector<Config> own = refiner_->plan();
    refiner_->load(second_->plan());
    merged_ += refiner_->merge(own);
    ++exchanges_;
  } else {
    merged_ += refiner_->merge(second_->plan());
  }
  second_->adopt(refiner_->plan());
  if (refiner_->soc() < best_) {
    best_ = refiner_->soc();
    sample();
  }
}

// After an epoch: a paired one in which this thread got less than
// refine_busy_share of a core found no free core, so the second refiner
// pauses (it would only take this thread's time); a paused one counts down.
void AnytimeLoop::pace_second(bool paired, double wall_ms, double cpu_ms) {
  if (!paired) {
    --pause_left_;
    ++paused_epochs_;
    return;
  }
  const bool measured =
      cpu_ms >= 0 && wall_ms >= 0.5 * params_.refine_epoch_ms;  // not a cut-short epoch
  if (measured && cpu_ms < params_.refine_busy_share * wall_ms) {
    pause_left_ = std::max(0, params_.refine_pause_epochs);
  }
}

// With a shared plan: the second refiner's best plan when it is better (it
// holds a best plan that this one has not seen when a change of this one's
// made the plan worse before it applied the second one's gains).
void AnytimeLoop::take_second_best() {
  second_->join();
  if (!second_->ready() || second_->failed() || second_->soc() >= best_) return;
  best_ = second_->soc();
  plan_ = second_->plan();
  sample();
}

// With a second refiner: epochs of refine_epoch_ms, each ended by an
// exchange. Without: one epoch up to the deadline.
void AnytimeLoop::run(double first_ms, Stats& stats) {
  stats.set("first_solution_ms", first_ms);
  stats.set("first_solution_soc", best_);
  curve_ = std::to_string(static_cast<long long>(first_ms)) + ":" + std::to_string(best_);
  bool more = true;
  while (more && !deadline_.expired() && rounds_left()) {
    const Deadline epoch_end = second_ ? deadline_.sooner(params_.refine_epoch_ms) : deadline_;
    const bool paired = second_ && pause_left_ == 0;
    const double wall0 = deadline_.elapsed_ms(), cpu0 = thread_cpu_ms();
    if (log_) refiner_->set_seed_parity(paired ? 0 : -1);
    if (paired) second_->start(epoch_end);
    while (more && !epoch_end.expired() && rounds_left()) more = round();
    if (paired) log_ ? take_second_best() : exchange();
    if (second_) {
      more = more || !refine_done();
      pace_second(paired, deadline_.elapsed_ms() - wall0, thread_cpu_ms() - cpu0);
    }
  }
  if (refiner_ && refiner_->soc() <= best_) plan_ = refiner_->plan();
  write_stats(stats);
}

void AnytimeLoop::write_stats(Stats& stats) const {
  stats.set("soc_over_time", curve_);
  stats.set("anytime_rounds", rounds_);
  stats.set("star_rounds", star_rounds_);
  stats.set("star_improvements", star_improvements_);
  if (refiner_) {
    stats.set("refine_iterations", refiner_->iterations());
    stats.set("refine_improvements", refiner_->improvements());
    stats.set("refine_worsenings", refiner_->worsenings());
    stats.set("refine_unchanged", refiner_->unchanged());
    stats.set("refine_expansions", static_cast<long long>(refiner_->expansions()));
    stats.set("refine_wasted_expansions", static_cast<long long>(refiner_->wasted_expansions()));
    stats.set("refine_weights", refiner_->weights());
    stats.set("refine_kinds", refiner_->kind_stats());
    stats.set("soc_over_expansions", work_curve_);
  }
  if (second_) {
    const Refiner* r2 = second_->refiner();
    stats.set("refine2_iterations", r2 != nullptr ? r2->iterations() : 0LL);
    stats.set("refine2_improvements", r2 != nullptr ? r2->improvements() : 0LL);
    stats.set("refine_exchanges", exchanges_);
    stats.set("refine2_paused_epochs", paused_epochs_);
    stats.set("refine_merged_soc", merged_);
    if (log_) {
      stats.set("refine_shared_changes", static_cast<long long>(log_->size()));
      stats.set("refine_lost_changes", refiner_->lost_changes() +
                                           (r2 != nullptr ? r2->lost_changes() : 0LL));
    }
    if (second_->failed()) stats.set("refine2_error", std::string("stopped by an exception"));
  }
  if (builder_) stats.set("refine_tables_built", static_cast<long long>(builder_->built()));
}

}  // namespace

void improve(const Instance& instance, DistanceTables& tables, const std::vector<int>& distances,
             const SolveOptions& options, double first_ms, const StarPort* star,
             std::vector<Config>& plan, Stats& stats) {
  AnytimeLoop(instance, tables, distances, options, star, plan).run(first_ms, stats);
}

}  // namespace mawpf::lacam
