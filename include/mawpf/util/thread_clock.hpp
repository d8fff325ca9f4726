#pragma once
// CPU time of the calling thread, for telling a free core from a busy one:
// a thread that got much less CPU than wall time shared its core.
#include <ctime>

namespace mawpf {

// Milliseconds of CPU time the calling thread has used; -1 where the clock is
// not available (then callers assume a free core).
inline double thread_cpu_ms() {
#if defined(CLOCK_THREAD_CPUTIME_ID)
  timespec ts{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return -1;
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
#else
  return -1;
#endif
}

}  // namespace mawpf
