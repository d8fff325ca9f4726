#include "mawpf/search/cell_distances.hpp"

#include <algorithm>

namespace mawpf {

void CellDistances::set(std::size_t i, std::uint16_t distance) {
  const int offset = distance - base_[i >> kBlockShift];
  if (offset < kEscape) {
    offset_[i] = static_cast<std::uint8_t>(offset);
  } else {
    offset_[i] = kEscape;
    exceptions_.emplace_back(static_cast<std::uint32_t>(i), distance);
  }
}

void CellDistances::compute(const MotionModel& model, int goal_cell) {
  const std::size_t passable = model.num_states() / model.states_per_cell();
  // The search runs on plain 16-bit distances in scratch memory of the
  // thread (reused by every table it builds, so warm in cache and no fresh
  // pages), then one pass in index order encodes them: a third of the time
  // of encoding as it searched (base and escape checks per reached cell).
  thread_local std::vector<std::uint16_t> dist_scratch;
  thread_local std::vector<std::uint32_t> queue_scratch;
  dist_scratch.assign(passable, kUnreachable);
  queue_scratch.resize(passable);  // each cell enters once
  // Raw pointers, so that the loop keeps them in registers (no thread-local
  // or vector reloads after each store).
  std::uint16_t* const dist = dist_scratch.data();
  std::uint32_t* const queue = queue_scratch.data();
  const std::uint32_t* const neighbours = model.passable_neighbours(0);
  const auto goal = static_cast<std::uint32_t>(model.passable_index(goal_cell));
  dist[goal] = 0;
  queue[0] = goal;
  std::size_t tail = 1;
  // 16-bit distances, as the state tables' labels: cells beyond 65,534
  // moves (only a maze-like map of millions of cells has them) stay
  // kUnreachable instead of wrapping around.
  for (std::size_t head = 0; head < tail; ++head) {
    const std::uint32_t p = queue[head];
    const std::uint32_t next = dist[p] + 1u;
    if (next >= kUnreachable) break;
    const std::uint32_t* around = neighbours + std::size_t{p} * 4;
    for (int d = 0; d < 4; ++d) {
      const std::uint32_t q = around[d];
      if (q == MotionModel::kNoNeighbour || dist[q] != kUnreachable) continue;
      dist[q] = static_cast<std::uint16_t>(next);
      queue[tail++] = q;
    }
  }
  offset_.assign(passable, kUnset);
  base_.assign((passable + kBlock - 1) / kBlock, kUnreachable);
  exceptions_.clear();
  // Base of a block: its least distance, so every offset is >= 0; in index
  // order the exceptions come sorted.
  for (std::size_t b = 0; b < base_.size(); ++b) {
    const std::size_t begin = b * kBlock, end = std::min(begin + kBlock, passable);
    std::uint16_t least = kUnreachable;
    for (std::size_t i = begin; i < end; ++i) least = std::min(least, dist[i]);
    base_[b] = least;
    if (least == kUnreachable) continue;
    for (std::size_t i = begin; i < end; ++i) {
      if (dist[i] != kUnreachable) set(i, dist[i]);
    }
  }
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
