#pragma once
// The refiners' shared plan (LacamParams::refine_shared): an append-only log
// of the accepted changes (an agent set and its new paths) that both
// refiners of an anytime run apply in the same order. Each refiner keeps its
// own copy of the plan (paths, reservation table) and brings it up to date
// with the changes that the other one appended since it last looked; it
// appends its own change only after it has caught up and checked that the
// change still fits (publish), so that the two copies are always the same
// plan, one log prefix apart. Why: with separate plans exchanged every epoch
// (the earlier design) the worse refiner threw its gains away, and paths
// passed between two diverged plans mostly no longer fitted; on one plan an
// improvement is lost only when the other refiner changed the same agents or
// paths in its way during the ~1 ms of the iteration.
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <vector>

#include "mawpf/model/state.hpp"

namespace mawpf::lacam {

struct PlanChange {
  std::vector<int> agents;
  std::vector<Path> paths;  // paths[k] is agents[k]'s new path
};

class ChangeLog {
 public:
  using Visit = std::function<void(const PlanChange&)>;
  explicit ChangeLog(int readers) : cursors_(static_cast<std::size_t>(readers), 0) {}

  // Calls `visit` on each change that `reader` has not seen yet, in log order,
  // under the lock.
  void catch_up(int reader, const Visit& visit);
  // Under one lock: catch_up(reader, visit), then, when `still_fits()` says
  // the change can go after those, appends it (the reader has it already).
  // Returns whether it was appended. `change` is moved from only after
  // still_fits() ran, so that may read it.
  bool publish(int reader, const Visit& visit, const std::function<bool()>& still_fits,
               PlanChange&& change);

  std::size_t size() const;  // changes appended in all

 private:
  void visit_new(int reader, const Visit& visit);  // the lock held
  void trim();                                     // the lock held

  mutable std::mutex mutex_;
  std::deque<PlanChange> changes_;  // from index base_ on; the ones before: seen by every reader
  std::size_t base_ = 0;
  std::vector<std::size_t> cursors_;  // per reader: the index of the next change to see
};

}  // namespace mawpf::lacam
