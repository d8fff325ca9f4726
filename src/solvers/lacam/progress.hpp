#pragma once
// LaCAM's progress line (-v 1, issue 12): about once a second on the log,
// so that a user sees a long run move: elapsed time, high-level nodes, PIBT
// calls, restarts, agents at their goal in the configuration being expanded,
// the best h so far, the endgame's attempts and the resident memory.
#include <cstdio>
#include <string>

#include "mawpf/solvers/solver.hpp"
#include "mawpf/util/memory_watch.hpp"

namespace mawpf::lacam::detail {

struct ProgressSnapshot {
  long long hl_nodes = 0, pibt_calls = 0, restarts = 0, best_h = 0;
  long long endgame_attempts = 0;  // parts tried by the endgame (endgame.hpp)
  int at_goal = 0, agents = 0;
};

class Progress {
 public:
  static constexpr double kIntervalMs = 1000;

  explicit Progress(const SolveOptions& options) : options_(&options), on_(options.logs(1)) {}
  // True when a line is due (cheap: one clock read), so that the caller
  // gathers the snapshot only then.
  bool due() const { return on_ && options_->deadline.elapsed_ms() >= next_ms_; }
  // A one-off line (the table warm-up, which runs before the search loop).
  void note(const std::string& what) {
    if (!on_) return;
    char line[200];
    std::snprintf(line, sizeof line, "lacam: %.1f s  %s  rss %zu MB", options_->deadline.elapsed_ms() / 1000,
                  what.c_str(), resident_bytes() >> 20);
    options_->log(line);
  }
  void print(const ProgressSnapshot& s) {
    const double now = options_->deadline.elapsed_ms();
    next_ms_ = now + kIntervalMs;
    // best_h is -1 right after a restart (no node since): printed as "-".
    const std::string best = s.best_h < 0 ? "-" : std::to_string(s.best_h);
    char line[240];
    std::snprintf(line, sizeof line,
                  "lacam: %.1f s  hl_nodes %lld  pibt_calls %lld  restarts %lld  at goal %d/%d  best h %s  "
                  "endgame %lld  rss %zu MB",
                  now / 1000, s.hl_nodes, s.pibt_calls, s.restarts, s.at_goal, s.agents, best.c_str(),
                  s.endgame_attempts, resident_bytes() >> 20);
    options_->log(line);
  }

 private:
  const SolveOptions* options_;
  bool on_;
  double next_ms_ = kIntervalMs;
};

}  // namespace mawpf::lacam::detail
