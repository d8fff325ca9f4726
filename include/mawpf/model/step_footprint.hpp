#pragma once
// The collision rule of SPEC section 4, in one place. MotionModel::footprint
// gives what one agent's step occupies (its start cell p, the swept cells in
// order from p, the entered cells, whether it changed cell); CollisionRule
// decides, under the model's follower mode, whether two footprints collide,
// and states the same rule for indexes of reserved steps (the reservation
// table of PP/LNS2, PIBT's horizon reservation), so that no solver encodes it
// again. The validator (src/validate/) keeps its own code, as the oracle.
#include <cstdint>

#include "mawpf/model/state.hpp"

namespace mawpf {

// One step's cells: Swept = {start + k*stride : k = 0..length} (the straight
// segment of SPEC 3), Entered = Swept without the start cell when the agent
// changed cell, else {start}. Departed = {start} when it changed cell, else
// empty; Swept = Entered + Departed.
struct StepFootprint {
  std::int32_t start = 0;   // p: the cell at the beginning of the step
  std::int32_t stride = 0;  // cell-id offset of one cell along the move (0 when staying)
  std::int32_t length = 0;  // cells advanced (0 when the agent stays on its cell)

  bool moved() const { return length > 0; }
  int end() const { return start + length * stride; }
  template <class F>
  void for_each_swept(F&& f) const {
    for (int k = 0, c = start; k <= length; ++k, c += stride) f(c);
  }
  template <class F>
  void for_each_entered(F&& f) const {
    if (length == 0) {
      f(start);
      return;
    }
    for (int k = 1, c = start + stride; k <= length; ++k, c += stride) f(c);
  }
  bool sweeps(int cell) const {
    for (int k = 0, c = start; k <= length; ++k, c += stride) {
      if (c == cell) return true;
    }
    return false;
  }
  bool enters(int cell) const { return (length == 0 || cell != start) && sweeps(cell); }
};

// True when the two steps (same time step, different agents) collide (SPEC 4):
// forbid: Swept_a and Swept_b meet; allow: Entered_a and Entered_b meet, or
// they swap (p_b in Entered_a and p_a in Entered_b).
bool steps_collide(const StepFootprint& a, const StepFootprint& b, FollowerMode mode);

// The rule of one model, also for indexes that store reserved steps cell by
// cell instead of pairs of footprints. Such an index keeps per (step, cell)
// the agents that *claim* the cell and, when needs_departures(), the agents
// that *depart* from it; for_each_claim says what a reserved step writes.
// A query footprint then collides with the reserved steps exactly when
// steps_collide would report it against one of them.
class CollisionRule {
 public:
  // An identity answer of an index: no other agent, or several (unknown which).
  static constexpr int kNone = -1;
  static constexpr int kSeveral = -2;

  explicit CollisionRule(const ModelParams& params) : mode_(params.follower) {}

  bool collide(const StepFootprint& a, const StepFootprint& b) const {
    return steps_collide(a, b, mode_);
  }
  // Whether an index must keep departures as well as claims.
  bool needs_departures() const { return mode_ == FollowerMode::kAllow; }

  // What a reserved step writes: claim(cell) for every cell it claims
  // (forbid: the swept cells; allow: the entered cells) and, when
  // needs_departures(), depart(cell) for its start cell when it moved.
  template <class Claim, class Depart>
  void for_each_claim(const StepFootprint& fp, Claim&& claim, Depart&& depart) const {
    if (mode_ == FollowerMode::kForbid) {
      fp.for_each_swept(claim);
      return;
    }
    fp.for_each_entered(claim);
    if (fp.moved()) depart(fp.start);
  }

  // Visits the collisions of `fp` with the reserved steps of other agents,
  // as seen through `index`, which answers for the same step:
  //   bool claimed(int cell)           another agent claims it (goal-holds included);
  //   int  departer(int cell)          the other agent departing from it (kNone, kSeveral);
  //   bool claims(int agent, int cell) that agent (kSeveral: possibly some other) claims it.
  // Calls on_hit() once per claimed cell of fp that another agent claims and
  // once per swap; stops when on_hit returns false.
  template <class Index, class OnHit>
  void visit_collisions(const StepFootprint& fp, const Index& index, OnHit&& on_hit) const {
    if (mode_ == FollowerMode::kForbid) {
      for (int k = 0, c = fp.start; k <= fp.length; ++k, c += fp.stride) {
        if (index.claimed(c) && !on_hit()) return;
      }
      return;
    }
    if (!fp.moved()) {
      if (index.claimed(fp.start)) on_hit();
      return;
    }
    for (int k = 1, c = fp.start + fp.stride; k <= fp.length; ++k, c += fp.stride) {
      if (index.claimed(c) && !on_hit()) return;
      // Swap: the agent departing from c (in our Entered) enters our start.
      const int j = index.departer(c);
      if (j != kNone && index.claims(j, fp.start) && !on_hit()) return;
    }
  }
  template <class Index>
  bool collides(const StepFootprint& fp, const Index& index) const {
    bool hit = false;
    visit_collisions(fp, index, [&] {
      hit = true;
      return false;
    });
    return hit;
  }

 private:
  FollowerMode mode_;
};

}  // namespace mawpf
