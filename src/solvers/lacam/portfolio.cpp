#include "solvers/lacam/portfolio.hpp"

#include <algorithm>
#include <chrono>
#include <string>
#include <thread>

#include "mawpf/solvers/lns2.hpp"

namespace mawpf::lacam {

bool second_thread_allowed(const Instance& instance, const SolveOptions& options) {
  const LacamParams& p = options.params.lacam;
  return p.anytime && p.anytime_iterations <= 0 && p.anytime_mode != AnytimeMode::kStar &&
         options.threads >= 2 && agent_states(instance) <= p.portfolio_max_work;
}

bool portfolio_applies(const Instance& instance, const SolveOptions& options) {
  return options.params.lacam.portfolio && second_thread_allowed(instance, options);
}

FirstPlanRace::FirstPlanRace(const SolveOptions& options)
    : options_(options), lns2_options_(options) {
  lns2_options_.deadline = options.deadline.cancellable();
  lns2_options_.threads = 1;
  lns2_options_.seed = options.seed ^ 0x6c6e73322d726163ULL;
  lns2_options_.params.lns2.refine = false;
  lns2_options_.params.lns2.max_iterations = 0;
  // One progress stream: the race reports LNS2's outcome itself.
  lns2_options_.verbosity = 0;
  lns2_options_.log = {};
}

bool FirstPlanRace::claim_for_lacam() {
  int expected = kNone;
  if (!winner_.compare_exchange_strong(expected, kLacam, std::memory_order_acq_rel)) return false;
  lns2_options_.deadline.cancel();
  return true;
}

void FirstPlanRace::run_lns2(const Instance& instance) {
  const double delay_ms =
      std::min(options_.params.lacam.portfolio_delay_ms, 0.2 * options_.deadline.limit_ms());
  while (options_.deadline.elapsed_ms() < delay_ms && !lns2_options_.deadline.expired()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (lns2_options_.deadline.expired()) return;
  try {
    Result result = lns2::solve(instance, lns2_options_);
    if (result.status != SolveStatus::kSolved) return;
    lns2_plan_ = std::move(result.plan);
    lns2_ms_ = options_.deadline.elapsed_ms();
    int expected = kNone;
    winner_.compare_exchange_strong(expected, kLns2, std::memory_order_acq_rel);
  } catch (...) {
    lns2_error_ = std::current_exception();
  }
}

Result FirstPlanRace::run(const Instance& instance, const std::function<Result()>& lacam) {
  std::thread lns2_thread([this, &instance] { run_lns2(instance); });
  Result result;
  try {
    result = lacam();
  } catch (...) {
    lns2_options_.deadline.cancel();
    lns2_thread.join();
    throw;
  }
  lns2_options_.deadline.cancel();
  lns2_thread.join();
  const bool lns2_first = winner_.load(std::memory_order_acquire) == kLns2;
  // An error of LNS2's (std::bad_alloc) matters only when LaCAM has no plan either.
  if (lns2_error_ && result.status != SolveStatus::kSolved) std::rethrow_exception(lns2_error_);
  result.stats.set("portfolio", std::string("lacam+lns2"));
  if (result.status == SolveStatus::kSolved) {
    result.stats.set("first_solver", std::string(lns2_first ? "lns2" : "lacam"));
  }
  if (lns2_ms_ >= 0) result.stats.set("lns2_first_ms", lns2_ms_);
  if (options_.logs(1)) {
    std::string line = "portfolio: neither LaCAM nor LNS2 found a plan";
    if (lns2_first) {
      line = "portfolio: LNS2 found the first plan (" +
             std::to_string(static_cast<long long>(lns2_ms_)) + " ms)";
    } else if (result.status == SolveStatus::kSolved) {
      line = "portfolio: LaCAM found the first plan";
    }
    options_.log(line);
  }
  return result;
}

}  // namespace mawpf::lacam
