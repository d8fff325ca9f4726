#include "solvers/lacam/parallel_searches.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "mawpf/util/background_release.hpp"
#include "mawpf/util/hash.hpp"
#include "solvers/lacam/lacam_search.hpp"

namespace mawpf::lacam {

bool parallel_searches_allowed(const SolveOptions& options) {
  return options.params.lacam.parallel_searches >= 2 && options.threads >= 2 &&
         !options.params.lacam.anytime;
}

namespace {

constexpr long long kNoEnd = std::numeric_limits<long long>::max() - 1;
// PIBT calls a search makes between two looks at the others' ends. Only how
// soon a loser stops; the plan does not depend on it.
constexpr long long kChunkCalls = 4096;

// One search: the first on the calling thread, the others on threads of their own.
struct Lane {
  SolveOptions options;                   // the others': the run's with a seed of their own, no log
  std::unique_ptr<detail::Search> owned;  // the others' searches, made on their thread
  detail::Search* search = nullptr;
  std::optional<Result> result;  // how it ended, unless it stopped as a loser
  long long ended_at = kNoEnd;   // PIBT calls at a definitive end (solved, unsolvable)
  double ended_ms = 0;           // and the run's time then
  std::exception_ptr error;
};

bool definitive(const Result& r) {
  return r.status == SolveStatus::kSolved || r.status == SolveStatus::kUnsolvable;
}

void lower_to(std::atomic<long long>& best, long long value) {
  long long seen = best.load();
  while (value < seen && !best.compare_exchange_weak(seen, value)) {
  }
}

// Runs the lane's search until it ends, or until it is past the fewest PIBT
// calls of a definitive end so far (`best`): it can no longer win. `run` is
// the run's deadline (its clock and output reserve, shared by every lane).
void run_lane(Lane& lane, const Instance& instance, SolverSetup& setup, const Deadline& run,
              std::atomic<long long>& best) {
  try {
    if (!lane.search) {
      lane.owned = std::make_unique<detail::Search>(instance, lane.options, &setup);
      lane.search = lane.owned.get();
      if (auto done = lane.search->begin()) {
        lane.result = std::move(done);
        return;
      }
    }
    for (;;) {
      const long long bound = best.load();
      const long long calls = lane.search->pibt_calls();
      if (calls > bound) return;
      // Up to bound + 1, so that an end at exactly `bound` is seen (ties go to the lower index).
      lane.result = lane.search->advance(std::min(bound + 1, calls + kChunkCalls));
      if (!lane.result) continue;
      if (definitive(*lane.result)) {
        lane.ended_at = lane.search->pibt_calls();
        lane.ended_ms = run.elapsed_ms();
        // The others may go on until the deadline: leave the time to write this plan (SPEC 7).
        const std::size_t states =
            lane.result->plan.size() * static_cast<std::size_t>(instance.num_agents());
        run.reserve_for_plan(states);
        lower_to(best, lane.ended_at);
      }
      return;
    }
  } catch (...) {
    lane.error = std::current_exception();
    best.store(-1);  // everyone stops
  }
}

// Searches after the first differ in more than the seed where the commit-steps
// rule is auto and gives 2 (`first_k`, the first search's): every second one commits 3
// configurations per first expansion (at 2,000 agents on warehouse-20-40-10-2-2, 9 of 10 seeds
// solved with 3 against 7 with 2, in docs/decisions.md "Commit steps"; it
// won 3 of the 4 runs tried here, 0.5-2.4 s sooner).
void diversify(SolveOptions& options, int first_k, std::size_t lane) {
  LacamParams& p = options.params.lacam;
  if (lane % 2 == 1 && p.commit_steps < 0 && first_k == 2) p.commit_steps = 3;
}

}  // namespace

Result run_parallel_searches(const Instance& instance, const SolveOptions& options,
                             detail::Search& first) {
  if (auto done = first.begin()) return std::move(*done);
  SolverSetup& setup = first.setup();
  // Exact tables grow as a search reads them; capped ones end at their radius.
  // On a huge state graph a second generator costs more memory than the
  // issue's budget leaves (LacamParams::parallel_searches_max_states).
  const bool small_graph =
      instance.model->num_states() <= options.params.lacam.parallel_searches_max_states;
  const bool shareable = small_graph && setup.tables().exact_radius() > 0 &&
                         setup.tables().complete_all(options.threads, options.deadline);
  if (!shareable) return std::move(*first.advance(std::numeric_limits<long long>::max()));
  const int searches = std::min(options.params.lacam.parallel_searches, options.threads);
  std::vector<Lane> lanes(static_cast<std::size_t>(searches));
  lanes[0].search = &first;  // with its own options
  for (std::size_t k = 1; k < lanes.size(); ++k) {
    lanes[k].options = options;
    lanes[k].options.seed = mix64(options.seed ^ (0x7061726c6c656c00ULL + k));
    lanes[k].options.threads = 1;
    lanes[k].options.verbosity = 0;
    lanes[k].options.log = {};
    diversify(lanes[k].options, first.commit_steps(), k);
  }
  if (options.logs(1)) options.log("lacam: " + std::to_string(searches) + " parallel searches");
  std::atomic<long long> best{kNoEnd};
  std::vector<std::thread> threads;
  try {
    for (std::size_t k = 1; k < lanes.size(); ++k) {
      threads.emplace_back(run_lane, std::ref(lanes[k]), std::cref(instance), std::ref(setup),
                           std::cref(options.deadline), std::ref(best));
    }
  } catch (const std::system_error&) {
    // No more threads to be had: the lanes not started do not run (and cannot win).
  }
  run_lane(lanes[0], instance, setup, options.deadline, best);
  for (std::thread& t : threads) t.join();
  for (const Lane& lane : lanes) {
    if (lane.error) std::rethrow_exception(lane.error);
  }
  // The definitive end after the fewest PIBT calls, ties to the lower index;
  // else (the deadline stopped them all) the first search's result.
  std::size_t winner = 0;
  for (std::size_t k = 1; k < lanes.size(); ++k) {
    if (lanes[k].ended_at < lanes[winner].ended_at) winner = k;
  }
  Result result = std::move(*lanes[winner].result);
  result.stats.set("parallel_searches", static_cast<long long>(searches));
  result.stats.set("parallel_winner", static_cast<long long>(winner));
  // How long the others took to pass the winner's PIBT calls (they might have ended sooner).
  if (lanes[winner].ended_at != kNoEnd) {
    result.stats.set("parallel_wait_ms", options.deadline.elapsed_ms() - lanes[winner].ended_ms);
  }
  for (Lane& lane : lanes) release_in_background(std::move(lane.owned));
  return result;
}

}  // namespace mawpf::lacam
