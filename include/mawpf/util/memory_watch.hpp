#pragma once
// The memory budget of a run (`solve --mem-limit MB`, issue 11). The process's
// resident set (/proc/self/statm) is compared with the budget at the places
// that already check the deadline, at most once per kCheckIntervalMs, so the
// solvers need no extra code: Deadline::expired() turns true once the budget
// is exceeded, and stays true. It is a soft limit: a run stops within one
// check interval of allocation (and one distance table) beyond it.
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace mawpf {

// Resident bytes of this process (0 when /proc is not there).
std::size_t resident_bytes();

class MemoryWatch {
 public:
  static constexpr double kCheckIntervalMs = 1.0;
  explicit MemoryWatch(std::size_t limit_bytes) : limit_bytes_(limit_bytes) {}
  // Thread-safe; sticky once true.
  bool exceeded();
  std::size_t limit_bytes() const { return limit_bytes_; }
  // The largest resident size this watch has seen.
  std::size_t peak_seen() const { return peak_.load(std::memory_order_relaxed); }

 private:
  std::size_t limit_bytes_;
  std::atomic<bool> exceeded_{false};
  std::atomic<std::int64_t> next_check_ns_{0};
  std::atomic<std::size_t> peak_{0};
};

}  // namespace mawpf
