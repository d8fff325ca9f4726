#pragma once
// A wall-clock deadline passed down to every solver (as in lacam3).
#include <chrono>

namespace mawpf {

class Deadline {
 public:
  using Clock = std::chrono::steady_clock;
  explicit Deadline(double limit_ms = 1e12) : start_(Clock::now()), limit_ms_(limit_ms) {}
  double elapsed_ms() const {
    return std::chrono::duration<double, std::milli>(Clock::now() - start_).count();
  }
  bool expired() const { return elapsed_ms() >= limit_ms_; }
  double limit_ms() const { return limit_ms_; }
  double remaining_ms() const { return limit_ms_ - elapsed_ms(); }

 private:
  Clock::time_point start_;
  double limit_ms_;
};

}  // namespace mawpf
