#pragma once
// L-step reservation of swept cells for PIBT for MAWPF (SPEC section 4, both
// follower modes). Dense arrays [L][cells] of agent ids (-1 = free) plus a
// list of touched entries, so a check is a few array reads and undo/reset
// costs only what was reserved (no full clears per generator call).
//
// A path is given as its start state plus the L states after it; step t
// (t = 0..L-1) is the transition into path[t].
//  - forbid: `occupied_[t][c]` = the agent sweeping c in step t.
//  - allow:  `entered_[t][c]` = the agent entering c in step t (its own cell
//    when it does not change cell), `origin_[t][c]` = the agent at c when
//    step t begins; a swap is p_j in Entered_i and p_i in Entered_j.
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <span>
#include <vector>

#include "mawpf/model/motion_model.hpp"
#include "mawpf/model/state.hpp"

namespace mawpf {

class HorizonReservation {
 public:
  // `model` is not owned and must outlive this object.
  HorizonReservation(const MotionModel& model, int horizon);

  int horizon() const { return horizon_; }
  // True when agent `agent` following `path` from `start` collides with a
  // reserved path in some step (only the first `steps` steps, default all).
  bool collides(const AgentState& start, std::span<const AgentState> path, int steps = -1) const;
  // True when the single step t (from -> to) collides with a reserved path.
  bool step_collides(int t, const AgentState& from, const AgentState& to) const {
    return allow_ ? step_collides_allow(t, from, to) : step_collides_forbid(t, from);
  }
  // Reserves the path; the caller has checked that it does not collide.
  void reserve(int agent, const AgentState& start, std::span<const AgentState> path, int steps = -1);

  // Undo support: mark() before reserving, undo(mark) to drop what followed.
  std::size_t mark() const { return touched_.size(); }
  void undo(std::size_t mark);
  void clear() { undo(0); }

  // Calls f(cell) for every cell swept in step t of the path (t = 0..L-1).
  template <class F>
  void for_each_cell(const AgentState& start, std::span<const AgentState> path, F&& f) const {
    AgentState prev = start;
    for (const AgentState& cur : path) {
      sweep(prev, [&](int c) { f(c); });
      prev = cur;
    }
  }

 private:
  // Cells swept when leaving `from` (speed v moves v cells along its heading).
  template <class F>
  void sweep(const AgentState& from, F&& f) const {
    f(from.cell);
    if (from.speed == 0) return;
    const int d = model_->delta(model_->params().direction(from.heading));
    for (int k = 1, c = from.cell; k <= from.speed; ++k) f(c += d);
  }
  // Calls f(cell) for the cells entered in a step (allow mode, SPEC 4).
  template <class F>
  void entered(const AgentState& from, const AgentState& to, F&& f) const {
    if (from.cell == to.cell) {
      f(from.cell);
      return;
    }
    sweep(from, [&](int c) {
      if (c != from.cell) f(c);
    });
  }
  bool step_collides_forbid(int t, const AgentState& from) const;
  bool step_collides_allow(int t, const AgentState& from, const AgentState& to) const;
  // The agent at a slot, -1 when free. Slots store ~agent, so that a free
  // slot is 0 and the layers come from calloc: untouched zero pages instead
  // of a memset of L x cells ints before the solver's first deadline check
  // (25 MB on a 1024 x 1024 map).
  std::int32_t at_slot(std::size_t at) const { return ~layers_[at]; }
  void set(std::size_t at, int agent) {
    layers_[at] = ~agent;
    touched_.push_back(static_cast<std::uint32_t>(at));
  }
  std::size_t occupied_at(int t, int cell) const {
    return static_cast<std::size_t>(t) * cells_ + cell;
  }
  std::size_t origin_at(int t, int cell) const {
    return static_cast<std::size_t>(horizon_ + t) * cells_ + cell;
  }

  const MotionModel* model_;
  int horizon_;
  int cells_;
  bool allow_;
  // Layer t (0..L-1): forbid swept / allow entered; allow only: layer L+t = origin.
  struct FreeDeleter {
    void operator()(std::int32_t* p) const { std::free(p); }
  };
  std::unique_ptr<std::int32_t[], FreeDeleter> layers_;
  std::vector<std::uint32_t> touched_;
};

}  // namespace mawpf
