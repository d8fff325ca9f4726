#pragma once
// The progress line of the shared setup (-v 1): the distance tables and the
// exact c*_i take most of a large run's first seconds (30 s for 2,000 agents
// on a 1000 x 1000 map), so a user sees them move too. Items are finished on
// several threads; whichever finishes one when a line is due prints it.
#include <atomic>
#include <cstdio>
#include <mutex>
#include <string>

#include "mawpf/solvers/solver.hpp"
#include "mawpf/util/memory_watch.hpp"

namespace mawpf {

class SetupProgress {
 public:
  static constexpr double kIntervalMs = 1000;

  SetupProgress(const SolveOptions& options, const char* phase, int total)
      : options_(&options), phase_(phase), total_(total), on_(options.logs(1)),
        next_ms_(options.deadline.elapsed_ms() + kIntervalMs) {}

  // Called by a worker thread after each item (thread-safe; one clock read
  // unless a line is due).
  void item_done() {
    const int done = ++done_;
    if (!on_) return;
    const double now = options_->deadline.elapsed_ms();
    if (now < next_ms_.load(std::memory_order_relaxed)) return;
    const std::lock_guard lock(mutex_);
    if (now < next_ms_) return;  // another thread printed it
    next_ms_ = now + kIntervalMs;
    char line[200];
    std::snprintf(line, sizeof line, "setup: %.1f s  %s %d/%d agents  rss %zu MB", now / 1000, phase_, done,
                  total_, resident_bytes() >> 20);
    options_->log(line);
  }

 private:
  const SolveOptions* options_;
  const char* phase_;
  int total_;
  bool on_;
  std::atomic<int> done_{0};
  std::atomic<double> next_ms_;
  std::mutex mutex_;
};

}  // namespace mawpf
