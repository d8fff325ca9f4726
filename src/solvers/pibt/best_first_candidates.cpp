#include "solvers/pibt/best_first_candidates.hpp"

#include <algorithm>

#include "mawpf/util/hash.hpp"

namespace mawpf::pibt {
namespace {

// Heap key: p + kOffset (p >= 1 - L >= -31), moves, arrival, push order.
constexpr int kOffset = 32;
constexpr std::uint64_t kOrderMask = (std::uint64_t{1} << 24) - 1;

std::uint64_t heap_key(int p, int moves, int arrival, std::uint32_t order) {
  return (static_cast<std::uint64_t>(p + kOffset) << 40) |
         (static_cast<std::uint64_t>(moves) << 32) | (static_cast<std::uint64_t>(arrival) << 24) |
         (order & kOrderMask);
}
// The ranking group of a key: (distance, moves).
std::uint64_t group_of(std::uint64_t key) { return key >> 32; }

constexpr auto kHeapOrder = [](const std::pair<std::uint64_t, std::uint32_t>& a,
                               const std::pair<std::uint64_t, std::uint32_t>& b) {
  return a.first > b.first;
};

}  // namespace

void BestFirstCandidates::begin(const AgentState& start, DistanceTable& table,
                                const HorizonReservation& reservation,
                                const AgentState* fixed_first) {
  table_ = &table;
  reservation_ = &reservation;
  nodes_.clear();
  heap_.clear();
  sequence_ = 0;
  if (++stamp_ == 0) {
    std::fill(slot_stamp_.begin(), slot_stamp_.end(), 0);
    stamp_ = 1;
  }
  used_ = 0;
  const MotionModel& model = paths_->model();
  if (!model.is_valid_state(start)) return;
  const std::uint32_t s = model.index(start);
  const std::uint32_t fixed = fixed_first ? model.index(*fixed_first) : kNone;
  for (const std::uint32_t first : paths_->successors(s)) {
    if (fixed != kNone && first != fixed) continue;
    const int changed = first != s ? 1 : 0;
    // Each first step roots a search of its own (candidates are per (first, last) pair).
    const auto root = static_cast<std::uint32_t>(nodes_.size());
    relax(start, first, kNone, root, 1, changed, changed);
  }
}

std::uint32_t& BestFirstCandidates::best_of(std::uint64_t key) {
  if (2 * (used_ + 1) > slot_keys_.size()) {
    // Grow (and rehash the live entries of this search).
    const std::size_t size = std::max<std::size_t>(1024, 2 * slot_keys_.size());
    std::vector<std::uint64_t> keys(size);
    std::vector<std::uint32_t> best(size), stamps(size, 0);
    for (std::size_t k = 0; k < slot_keys_.size(); ++k) {
      if (slot_stamp_[k] != stamp_) continue;
      std::size_t at = mix64(slot_keys_[k]) & (size - 1);
      while (stamps[at] == stamp_) at = (at + 1) & (size - 1);
      keys[at] = slot_keys_[k];
      best[at] = slot_best_[k];
      stamps[at] = stamp_;
    }
    slot_keys_.swap(keys);
    slot_best_.swap(best);
    slot_stamp_.swap(stamps);
  }
  const std::size_t mask = slot_keys_.size() - 1;
  std::size_t at = mix64(key) & mask;
  while (slot_stamp_[at] == stamp_) {
    if (slot_keys_[at] == key) return slot_best_[at];
    at = (at + 1) & mask;
  }
  slot_stamp_[at] = stamp_;
  slot_keys_[at] = key;
  slot_best_[at] = kNone;
  ++used_;
  return slot_best_[at];
}

void BestFirstCandidates::relax(const AgentState& from, std::uint32_t state, std::uint32_t parent,
                                std::uint32_t root, int depth, int moves, int arrival) {
  std::uint32_t& best = best_of(node_key(root, depth, state));
  if (best != kNone) {
    const Node& old = nodes_[best];
    // Equal labels keep the first one, as the full set's dynamic program does.
    if (old.status == kSettled || old.moves < moves || (old.moves == moves && old.arrival <= arrival))
      return;
  }
  if (reservation_->step_collides(depth - 1, from, paths_->state_at(state))) return;
  const std::uint16_t d = table_->get_index(state);
  if (d == DistanceTable::kUnreachable) return;  // no last state below reaches the goal
  // Its heap entry stays and is skipped when popped.
  if (best != kNone) nodes_[best].status = kSuperseded;
  const auto id = static_cast<std::uint32_t>(nodes_.size());
  best = id;  // `best` points into the slot table, which nodes_ does not move
  nodes_.push_back(Node{state, parent, parent == kNone ? id : root,
                        static_cast<std::uint8_t>(depth), static_cast<std::uint8_t>(moves),
                        static_cast<std::uint8_t>(arrival), kOpen});
  const int p = static_cast<int>(d) - (horizon_ - depth);
  heap_.emplace_back(heap_key(p, moves, arrival, sequence_++), id);
  std::push_heap(heap_.begin(), heap_.end(), kHeapOrder);
}

void BestFirstCandidates::expand(std::uint32_t id) {
  const Node node = nodes_[id];
  const int depth = node.depth + 1;
  const AgentState& from = paths_->state_at(node.state);
  for (const std::uint32_t next : paths_->successors(node.state)) {
    const bool changes = next != node.state;
    relax(from, next, id, node.root, depth, node.moves + (changes ? 1 : 0),
          changes ? depth : node.arrival);
  }
}

bool BestFirstCandidates::next_group(std::vector<std::uint32_t>& group) {
  group.clear();
  std::uint64_t current = 0;
  while (!heap_.empty()) {
    const auto [key, id] = heap_.front();
    // Keys only grow along a path, so nothing popped later joins this group.
    if (!group.empty() && group_of(key) != current) break;
    std::pop_heap(heap_.begin(), heap_.end(), kHeapOrder);
    heap_.pop_back();
    Node& node = nodes_[id];
    if (node.status != kOpen) continue;  // superseded
    node.status = kSettled;
    if (node.depth == horizon_) {
      if (group.empty()) current = group_of(key);
      group.push_back(id);
    } else {
      expand(id);
    }
  }
  return !group.empty();
}

void BestFirstCandidates::path(std::uint32_t leaf, std::span<AgentState> out) const {
  std::uint32_t at = leaf;
  for (std::size_t t = out.size(); t-- > 0; at = nodes_[at].parent)
    out[t] = paths_->state_at(nodes_[at].state);
}

}  // namespace mawpf::pibt
