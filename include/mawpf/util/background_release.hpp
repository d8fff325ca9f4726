#pragma once
// Destroys a large structure on a detached thread, so that the caller does not
// wait while its pages are handed back to the kernel. Why: the time limit is a
// wall-clock promise for the whole run (SPEC 7), and freeing the distance
// tables of a big instance one by one (hundreds of separate mappings, 740 MB at
// 1,600 agents on warehouse-20-40-10-2-2) took 100-200 ms after the search had
// stopped, before the result file could be written. A process that exits while
// the thread still runs loses nothing: the kernel reclaims the rest at once.
#include <cstddef>
#include <system_error>
#include <thread>
#include <utility>

namespace mawpf {

// Below this many bytes the structure is destroyed in place: a thread costs
// more than it saves.
inline constexpr std::size_t kBackgroundReleaseBytes = std::size_t{32} << 20;

template <typename T>
void release_in_background(T&& garbage) {
  try {
    std::thread([owned = std::forward<T>(garbage)]() mutable {
      T dropped = std::move(owned);  // destroyed here, on this thread
    }).detach();
  } catch (const std::system_error&) {
    // No thread to be had (resource limits): the lambda that owned the
    // structure has been destroyed already, so it was released in place.
  }
}

}  // namespace mawpf
