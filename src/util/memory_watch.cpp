#include "mawpf/util/memory_watch.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>

namespace mawpf {

std::size_t resident_bytes() {
  // statm: "size resident shared ..." in pages; read without iostreams (called from hot loops).
  const int fd = ::open("/proc/self/statm", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  char buffer[128];
  const ssize_t got = ::read(fd, buffer, sizeof buffer - 1);
  ::close(fd);
  if (got <= 0) return 0;
  buffer[got] = '\0';
  char* rest = nullptr;
  std::strtoull(buffer, &rest, 10);
  const unsigned long long pages = std::strtoull(rest, nullptr, 10);
  return static_cast<std::size_t>(pages) * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
}

bool MemoryWatch::exceeded() {
  if (exceeded_.load(std::memory_order_relaxed)) return true;
  const std::int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                               std::chrono::steady_clock::now().time_since_epoch())
                               .count();
  std::int64_t next = next_check_ns_.load(std::memory_order_relaxed);
  // One thread per interval reads /proc; the others go on.
  const auto interval_ns = static_cast<std::int64_t>(kCheckIntervalMs * 1e6);
  if (now < next || !next_check_ns_.compare_exchange_strong(next, now + interval_ns)) return false;
  const std::size_t rss = resident_bytes();
  if (rss > peak_.load(std::memory_order_relaxed)) peak_.store(rss, std::memory_order_relaxed);
  if (rss > limit_bytes_) exceeded_.store(true, std::memory_order_relaxed);
  return exceeded_.load(std::memory_order_relaxed);
}

}  // namespace mawpf
