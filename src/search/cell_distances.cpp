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

void CellDistances::compute(const MotionModel& model, int goal_cell, const LaneGuidance* lanes, LaneCosts costs) {
  const std::size_t passable = model.num_states() / model.states_per_cell();
  // The search runs on plain 16-bit distances in scratch memory of the
  // thread (reused by every table it builds, so warm in cache and no fresh
  // pages), then one pass in index order encodes them: a third of the time
  // of encoding as it searched (base and escape checks per reached cell).
  thread_local std::vector<std::uint16_t> dist_scratch;
  dist_scratch.assign(passable, kUnreachable);
  const auto goal = static_cast<std::uint32_t>(model.passable_index(goal_cell));
  if (lanes != nullptr && costs.any()) {
    search_with_lanes(model, goal, *lanes, costs, dist_scratch.data());
  } else {
    search(model, goal, dist_scratch.data());
  }
  encode(dist_scratch.data(), passable);
}

void CellDistances::search(const MotionModel& model, std::uint32_t goal, std::uint16_t* const dist) {
  thread_local std::vector<std::uint32_t> queue_scratch;
  queue_scratch.resize(model.num_states() / model.states_per_cell());  // each cell enters once
  // Raw pointers, so that the loop keeps them in registers (no thread-local
  // or vector reloads after each store).
  std::uint32_t* const queue = queue_scratch.data();
  const std::uint32_t* const neighbours = model.passable_neighbours(0);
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
}

// Dial's algorithm: every move costs 1 to costs.max_move(), so a ring of
// more than max_move() buckets holds every distance still open (a power of
// two: a mask instead of a division per push). A cell may enter again when a
// cheaper way turns up; the stale entry is skipped. The cost of a move comes
// from a table over the cell's lane bits and the direction, filled once per
// search (1,024 entries) instead of two bit tests per relaxation. The buckets
// keep their capacity in thread-local scratch (no fresh pages per table).
void CellDistances::search_with_lanes(const MotionModel& model, std::uint32_t goal, const LaneGuidance& lanes,
                                      const LaneCosts& costs, std::uint16_t* const dist) {
  std::uint32_t ring_size = 1;
  while (ring_size <= static_cast<std::uint32_t>(costs.max_move())) ring_size *= 2;
  const std::uint32_t mask = ring_size - 1;
  thread_local std::vector<std::vector<std::uint32_t>> ring;
  ring.resize(ring_size);
  for (auto& bucket : ring) bucket.clear();
  // cost_of[moves << 2 | dir]: 1 + the extra cost of the move q -> p, which
  // leaves q in direction dir (LaneGuidance::extra_of).
  std::uint8_t cost_of[256 * 4];
  for (unsigned bits = 0; bits < 256; ++bits) {
    for (int dir = 0; dir < 4; ++dir) {
      cost_of[bits << 2 | dir] = static_cast<std::uint8_t>(1 + LaneGuidance::extra_of(bits, dir, costs));
    }
  }
  const std::uint32_t* const neighbours = model.passable_neighbours(0);
  dist[goal] = 0;
  ring[0].push_back(goal);
  std::size_t open = 1;
  const auto dearest = static_cast<std::uint32_t>(costs.max_move());
  for (std::uint32_t d = 0; open > 0 && d + dearest < kUnreachable; ++d) {
    std::vector<std::uint32_t>& bucket = ring[d & mask];
    // Every cost lies in [1, max_move()], below the ring's size, so no
    // relaxation appends to the bucket being read.
    for (const std::uint32_t p : bucket) {
      if (dist[p] != d) continue;
      const std::uint32_t* around = neighbours + std::size_t{p} * 4;
      for (int dir = 0; dir < 4; ++dir) {
        const std::uint32_t q = around[dir];
        if (q == MotionModel::kNoNeighbour) continue;
        // The backward search relaxes the move q -> p, opposite to dir.
        const std::uint32_t next = d + cost_of[static_cast<std::uint32_t>(lanes.moves(q)) << 2 | ((dir + 2) & 3)];
        if (next >= dist[q]) continue;
        dist[q] = static_cast<std::uint16_t>(next);
        ring[next & mask].push_back(q);
        ++open;
      }
    }
    open -= bucket.size();
    bucket.clear();
  }
}

void CellDistances::encode(const std::uint16_t* dist, std::size_t passable) {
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
