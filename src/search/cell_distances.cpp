#include "mawpf/search/cell_distances.hpp"

#include <algorithm>

namespace mawpf {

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

void CellDistances::compute(const MotionModel& model, int goal_cell) {
  const std::size_t passable = model.num_states() / model.states_per_cell();
  offset_.assign(passable, kUnset);
  base_.assign((passable + kBlock - 1) / kBlock, kUnreachable);
  exceptions_.clear();
  // Layer by layer, so a popped cell's distance is the layer count, not a
  // lookup (an exception is not searchable before the list is sorted); in
  // passable indices, so a cell costs its neighbour list and their offsets.
  // A BFS layer is small (thousands of cells), so these stay on the heap
  // instead of becoming fresh mappings per table.
  std::vector<std::uint32_t> layer{static_cast<std::uint32_t>(model.passable_index(goal_cell))}, next;
  set(layer[0], 0);
  // 16-bit distances, as the state tables' labels: cells beyond 65,534
  // moves (only a maze-like map of millions of cells has them) stay
  // kUnreachable instead of wrapping around.
  for (std::uint16_t distance = 1; !layer.empty() && distance < kUnreachable; ++distance) {
    next.clear();
    for (const std::uint32_t p : layer) {
      const std::uint32_t* around = model.passable_neighbours(p);
      for (int d = 0; d < 4; ++d) {
        const std::uint32_t q = around[d];
        if (q == MotionModel::kNoNeighbour || offset_[q] != kUnset) continue;
        set(q, distance);
        next.push_back(q);
      }
    }
    layer.swap(next);
  }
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
