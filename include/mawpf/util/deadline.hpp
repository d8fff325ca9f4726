#pragma once
// A wall-clock deadline passed down to every solver (as in lacam3). It may
// carry the run's memory budget (memory_watch.hpp): expired() is then also
// true once the budget is exceeded, so every place that stops at the deadline
// also stops at the budget; memory_exceeded() tells the two apart. A
// cancellable copy also expires when another thread cancels it (a portfolio
// stops the solver that lost the race for the first solution).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>

#include "mawpf/util/memory_watch.hpp"

namespace mawpf {

class Deadline {
 public:
  using Clock = std::chrono::steady_clock;
  explicit Deadline(double limit_ms = 1e12, std::shared_ptr<MemoryWatch> memory = nullptr)
      : start_(Clock::now()), limit_ms_(limit_ms), memory_(std::move(memory)) {}
  double elapsed_ms() const {
    return std::chrono::duration<double, std::milli>(Clock::now() - start_).count();
  }
  bool expired() const {
    return elapsed_ms() >= limit_ms_ || (memory_ && memory_->exceeded()) ||
           (cancelled_ && cancelled_->load(std::memory_order_relaxed));
  }
  bool memory_exceeded() const { return memory_ && memory_->exceeded(); }
  double limit_ms() const { return limit_ms_; }
  double remaining_ms() const { return limit_ms_ - elapsed_ms(); }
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

 private:
  Clock::time_point start_;
  double limit_ms_;
  std::shared_ptr<MemoryWatch> memory_;  // shared by copies: one budget per run
  std::shared_ptr<std::atomic<bool>> cancelled_;  // cancellable(): shared by copies
};

}  // namespace mawpf
