#pragma once
// Private to src/search: a tiny parallel loop over agent indices.
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace mawpf {

// Runs work(state, i) for i = 0..n-1 on `threads` threads while keep_going()
// holds (checked before each item); each thread makes its own state with
// make_state() before its first item (scratch reused item after item). An
// exception in any thread (std::bad_alloc) stops the others at their next
// item and is rethrown on the caller's thread, so it never reaches
// std::terminate.
template <class MakeState, class Work, class KeepGoing>
void for_each_index_with_state(int n, int threads, MakeState make_state, Work work, KeepGoing keep_going) {
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  if (n <= 0 || !keep_going()) return;  // no threads started for nothing
  auto loop = [&] {
    try {
      int i = next++;
      if (i >= n || !keep_going()) return;
      auto state = make_state();
      for (; i < n && keep_going(); i = next++) work(state, i);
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

// As above without a per-thread state: work(i).
template <class Work, class KeepGoing>
void for_each_index_on_threads(int n, int threads, Work work, KeepGoing keep_going) {
  for_each_index_with_state(
      n, threads, [] { return 0; }, [&](int&, int i) { work(i); }, keep_going);
}

}  // namespace mawpf
