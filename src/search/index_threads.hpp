#pragma once
// Private to src/search: a tiny parallel loop over agent indices.
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace mawpf {

// Runs work(i) for i = 0..n-1 on `threads` threads while keep_going() holds
// (checked before each item). An exception in any thread (std::bad_alloc)
// stops the others at their next item and is rethrown on the caller's
// thread, so it never reaches std::terminate.
template <class Work, class KeepGoing>
void for_each_index_on_threads(int n, int threads, Work work, KeepGoing keep_going) {
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  if (n <= 0 || !keep_going()) return;  // no threads started for nothing
  auto loop = [&] {
    try {
      for (int i = next++; i < n && keep_going(); i = next++) work(i);
    } catch (...) {
      const std::lock_guard lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next = n;
    }
  };
  {
    std::vector<std::jthread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(loop);
    loop();
  }
  if (failure) std::rethrow_exception(failure);
}


}  // namespace mawpf
