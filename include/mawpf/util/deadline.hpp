#pragma once
// A wall-clock deadline passed down to every solver (as in lacam3). It may
// carry the run's memory budget (memory_watch.hpp): expired() is then also
// true once the budget is exceeded, so every place that stops at the deadline
// also stops at the budget; memory_exceeded() tells the two apart. A
// cancellable copy also expires when another thread cancels it (a portfolio
// stops the solver that lost the race for the first solution). A copy made
// with_output_reserve() ends early by the time that writing the run's current
// best plan will take (reserve_for_plan): anytime solvers stop at the limit
// with a plan in hand, and SPEC 7 counts the result file within the limit.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <memory>

#include "mawpf/util/memory_watch.hpp"

namespace mawpf {

class Deadline {
 public:
  using Clock = std::chrono::steady_clock;
  explicit Deadline(double limit_ms = 1e12, std::shared_ptr<MemoryWatch> memory = nullptr)
      : start_(Clock::now()),
        limit_ms_(limit_ms),
        run_limit_ms_(limit_ms),
        memory_(std::move(memory)) {}
  double elapsed_ms() const {
    return std::chrono::duration<double, std::milli>(Clock::now() - start_).count();
  }
  bool expired() const {
    return elapsed_ms() >= end_ms() || (memory_ && memory_->exceeded()) ||
           (cancelled_ && cancelled_->load(std::memory_order_relaxed));
  }
  bool memory_exceeded() const { return memory_ && memory_->exceeded(); }
  double limit_ms() const { return limit_ms_; }
  double remaining_ms() const { return end_ms() - elapsed_ms(); }
  // The same run's deadline (same start and memory budget) moved up to at
  // most `ms` from now: a budget for one phase of the run.
  Deadline sooner(double ms) const {
    Deadline d = *this;
    d.limit_ms_ = std::min(limit_ms_, elapsed_ms() + ms);
    return d;
  }
  // The same deadline with a cancel flag of its own, shared by its copies.
  Deadline cancellable() const {
    Deadline d = *this;
    d.cancelled_ = std::make_shared<std::atomic<bool>>(false);
    return d;
  }
  // Makes this deadline and its copies expire now (any thread; no-op unless cancellable()).
  void cancel() const {
    if (cancelled_) cancelled_->store(true, std::memory_order_relaxed);
  }
  // The same deadline with an output reserve of its own, shared by its copies
  // (also those made sooner(), whose own phase ends are not moved).
  Deadline with_output_reserve() const {
    Deadline d = *this;
    d.reserve_ms_ = std::make_shared<std::atomic<double>>(0.0);
    return d;
  }
  // The run's best plan now has `states` agent states (time steps x agents):
  // the run ends early by what validating, formatting and writing that many
  // states and exiting take (any thread; no-op without with_output_reserve()).
  void reserve_for_plan(std::size_t states) const {
    if (reserve_ms_) reserve_ms_->store(reserve_ms_for(states), std::memory_order_relaxed);
  }
  // As reserve_for_plan, but never lowers the reserve: for searches side by
  // side that each reserve for their deepest node (the largest one counts).
  void reserve_at_least_for_plan(std::size_t states) const {
    if (!reserve_ms_) return;
    const double want = reserve_ms_for(states);
    double have = reserve_ms_->load(std::memory_order_relaxed);
    while (have < want && !reserve_ms_->compare_exchange_weak(have, want, std::memory_order_relaxed)) {
    }
  }
  double reserve_ms() const {
    return reserve_ms_ ? reserve_ms_->load(std::memory_order_relaxed) : 0.0;
  }

  // Measured at 400 agents on warehouse-20-40-10-2-2 (129,000 states, 650 MB
  // peak, 2-core EPYC): validate, format and write took 130 ns a state, and
  // the solver's teardown and the process exit about 35 ms. Twice that, for
  // slower machines of the same kind (docs/decisions.md, "The output reserve").
  static constexpr double kReserveBaseMs = 40.0;
  static constexpr double kReserveMsPerState = 260e-6;

 private:
  static double reserve_ms_for(std::size_t states) {
    return kReserveBaseMs + kReserveMsPerState * static_cast<double>(states);
  }
  // Where the run ends: the limit, or a phase's end when sooner() moved it,
  // and the run's limit less the output reserve.
  double end_ms() const {
    return reserve_ms_
               ? std::min(limit_ms_, run_limit_ms_ - reserve_ms_->load(std::memory_order_relaxed))
               : limit_ms_;
  }

  Clock::time_point start_;
  double limit_ms_;
  double run_limit_ms_;                              // the limit before any sooner()
  std::shared_ptr<MemoryWatch> memory_;              // shared by copies: one budget per run
  std::shared_ptr<std::atomic<bool>> cancelled_;     // cancellable(): shared by copies
  std::shared_ptr<std::atomic<double>> reserve_ms_;  // with_output_reserve(): shared by copies
};

}  // namespace mawpf
