#pragma once
// The open list of a guided backward search (DistanceTable with a focus):
// A* from the goal towards one state's cell, the agent's start, instead of a
// breadth-first ball around the goal. Every state it closes has its exact
// distance, as with breadth-first order; it only closes them in another order
// (nearest the start-goal corridor first), so the states a search of the
// agent reads (near its path) are known after far fewer expansions: 15% of
// the reachable states instead of 54% at c*_i + 8 for 800 agents on
// warehouse-20-40-10-2-2, 34% instead of 60% at 200 on random-64-64-20.
//
// h(s) = ceil(manhattan(focus, s) / Vmax): one step moves at most Vmax cells
// in a straight line, so h is consistent (it changes by at most 1 per step). With unit steps f = g + h
// then grows by 0, 1 or 2 per expansion: three buckets in a ring hold the
// whole open list. A state may be pushed again with a smaller g (lazy
// deletion: a closed state is skipped when popped); its first pop has its
// exact distance (consistency).
#include <array>
#include <cstdint>
#include <vector>

#include "mawpf/model/motion_model.hpp"

namespace mawpf {

class GuidedFrontier {
 public:
  // False when the map is too large for 16-bit h: use breadth-first order.
  bool start(const MotionModel& model, int focus_cell);
  bool closed(std::uint32_t s) const { return (closed_[s >> 6] >> (s & 63)) & 1; }
  void close(std::uint32_t s) { closed_[s >> 6] |= std::uint64_t{1} << (s & 63); }
  // The goal state (passable index of its cell) at g = 0: the first entry, which sets f.
  void seed(std::uint32_t s, std::uint32_t passable) {
    f_ = h_[passable];
    current_ = static_cast<std::uint32_t>(f_ % 3);
    push(s, passable, 0);
  }
  // Pushes state s (in the cell of passable index `passable`) at g, its label
  // distance; f = g + h is in [f(), f() + 2] (consistency).
  void push(std::uint32_t s, std::uint32_t passable, int g) {
    // (g + h) % 3 without a division: f - f() is 0, 1 or 2 and current_ = f() % 3.
    std::uint32_t bucket = current_ + static_cast<std::uint32_t>(g + h_[passable] - f_);
    if (bucket >= 3) bucket -= 3;
    buckets_[bucket].push_back(s);
  }
  // The first entry of the least f not closed yet, or kNone when none is left.
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  std::uint32_t pop() {
    for (;;) {
      const std::vector<std::uint32_t>& bucket = buckets_[current_];
      if (head_ < bucket.size()) {
        const std::uint32_t s = bucket[head_++];
        if (!closed(s)) return s;
      } else if (!next_bucket()) {
        return kNone;
      }
    }
  }
  bool empty() const {
    return head_ >= buckets_[current_].size() && buckets_[(current_ + 1) % 3].empty() &&
           buckets_[(current_ + 2) % 3].empty();
  }
  // The least f of the open entries (their bucket's).
  int front_f() {
    while (head_ >= buckets_[current_].size() && next_bucket()) {
    }
    return f_;
  }
  void release();  // frees everything (a completed search)
  std::size_t bytes() const;

 private:
  bool next_bucket();  // moves to the next non-empty bucket; false when all are empty
  std::vector<std::uint16_t> h_;        // per passable index
  std::vector<std::uint64_t> closed_;   // per state index, a bit
  std::array<std::vector<std::uint32_t>, 3> buckets_;  // bucket f % 3
  std::uint32_t current_ = 0;  // the bucket of f_
  std::size_t head_ = 0;       // its next entry
  int f_ = 0;
};

}  // namespace mawpf
