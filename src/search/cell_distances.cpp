#include "mawpf/search/cell_distances.hpp"

#include <algorithm>

namespace mawpf {

namespace {
constexpr std::uint32_t kLayerEnd = 0xFFFFFFFFu;  // separates BFS layers in the queue
}

// Breadth-first order reaches a block first at its least distance, so the
// first distance set in a block is its base and every later offset is >= 0.
void CellDistances::set(std::size_t i, std::uint16_t distance) {
  std::uint16_t& base = base_[i >> kBlockShift];
  if (base == kUnreachable) base = distance;
  const int offset = distance - base;
  if (offset < kEscape) {
    offset_[i] = static_cast<std::uint8_t>(offset);
  } else {
    offset_[i] = kEscape;
    exceptions_.emplace_back(static_cast<std::uint32_t>(i), distance);
  }
}

void CellDistances::compute(const MotionModel& model, int goal_cell, std::deque<std::uint32_t>& queue) {
  const std::size_t passable = model.num_states() / model.states_per_cell();
  offset_.assign(passable, kUnset);
  base_.assign((passable + kBlock - 1) / kBlock, kUnreachable);
  exceptions_.clear();
  // The distance of a popped cell is the layer count, not a lookup (an
  // exception is not searchable before the list is sorted).
  std::uint16_t distance = 0;
  set(model.passable_index(goal_cell), 0);
  queue.push_back(static_cast<std::uint32_t>(goal_cell));
  queue.push_back(kLayerEnd);
  while (!queue.empty()) {
    const std::uint32_t c = queue.front();
    queue.pop_front();
    if (c == kLayerEnd) {
      if (queue.empty()) break;
      // 16-bit distances, as the state tables' labels: cells beyond 65,534
      // moves (only a maze-like map of millions of cells has them) stay
      // kUnreachable instead of wrapping around.
      if (++distance == kUnreachable - 1) break;
      queue.push_back(kLayerEnd);
      continue;
    }
    const int cell = static_cast<int>(c);
    for (int d = 0; d < 4; ++d) {
      if (model.free_run(cell, d) < 1) continue;
      const int n = cell + model.delta(d);
      const std::size_t i = model.passable_index(n);
      if (offset_[i] != kUnset) continue;
      set(i, static_cast<std::uint16_t>(distance + 1));
      queue.push_back(static_cast<std::uint32_t>(n));
    }
  }
  queue.clear();
  std::sort(exceptions_.begin(), exceptions_.end());
  exceptions_.shrink_to_fit();
}

std::uint16_t CellDistances::exception(std::size_t i) const {
  const auto it = std::lower_bound(exceptions_.begin(), exceptions_.end(),
                                   std::pair<std::uint32_t, std::uint16_t>{static_cast<std::uint32_t>(i), 0});
  return it != exceptions_.end() && it->first == i ? it->second : kUnreachable;
}

std::size_t CellDistances::bytes() const {
  return offset_.capacity() + base_.capacity() * sizeof(std::uint16_t) +
         exceptions_.capacity() * sizeof(exceptions_.front());
}

}  // namespace mawpf
