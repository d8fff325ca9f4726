#pragma once
// The race for the first solution of `lacam --anytime` (LacamParams::
// portfolio): while LaCAM searches on the calling thread, LNS2 looks for its
// first collision-free plan (soft prioritized planning, then repair; no
// refinement) on a second thread with tables of its own. The first plan
// found wins and goes to the anytime phase on the calling thread; the loser
// stops (LNS2 through a cancelled deadline, LaCAM at its next high-level
// iteration). LaCAM's own search is unchanged: when it wins, its plan and its
// LaCAM* graph are the ones it finds alone. LNS2 starts only after
// LacamParams::portfolio_delay_ms (at most a fifth of the time limit), so
// that it does not slow LaCAM where LaCAM is quick.
//
// Only bounded by time (the winner depends on timing: iteration-bounded runs
// stay reproducible without it), with threads >= 2, in the anytime modes that
// refine (a plan of LNS2's is not in LaCAM*'s graph), and where agents x
// states <= LacamParams::portfolio_max_work.
#include <atomic>
#include <exception>
#include <functional>
#include <vector>

#include "mawpf/solvers/solver.hpp"

namespace mawpf::lacam {

// What both uses of the second thread need (the race and the second
// refiner): --anytime bounded by time, threads >= 2, a mode that refines,
// agents x states <= LacamParams::portfolio_max_work.
bool second_thread_allowed(const Instance& instance, const SolveOptions& options);
bool portfolio_applies(const Instance& instance, const SolveOptions& options);

class FirstPlanRace {
 public:
  explicit FirstPlanRace(const SolveOptions& options);

  // Runs `lacam` (LaCAM's search, which calls claim_for_lacam() and
  // lns2_won()) against LNS2 on a second thread; returns LaCAM's result with
  // the race's stats added (portfolio, first_solver, lns2_first_ms).
  Result run(const Instance& instance, const std::function<Result()>& lacam);

  // LaCAM has a solution: true when it is the first (LNS2 is stopped), false
  // when LNS2's plan came first.
  bool claim_for_lacam();
  // LNS2's plan came first (then take it once with take_lns2_plan()).
  bool lns2_won() const { return winner_.load(std::memory_order_acquire) == kLns2; }
  std::vector<Config> take_lns2_plan() { return std::move(lns2_plan_); }
  double lns2_ms() const { return lns2_ms_; }

 private:
  enum Winner : int { kNone = 0, kLacam = 1, kLns2 = 2 };
  void run_lns2(const Instance& instance);

  const SolveOptions& options_;
  SolveOptions lns2_options_;  // cancellable deadline, one thread, no refinement
  std::atomic<int> winner_{kNone};
  std::vector<Config> lns2_plan_;  // written by LNS2's thread before it claims
  double lns2_ms_ = -1;
  std::exception_ptr lns2_error_;
};

}  // namespace mawpf::lacam
