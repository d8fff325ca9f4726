#pragma once
// L-step reservation for PIBT for MAWPF: per step t, the cells that reserved
// paths claim and depart from, as the model's CollisionRule says
// (model/step_footprint.hpp). Dense arrays [L][cells] of agent ids (-1 =
// free) plus a list of touched entries, so a check is a few array reads and
// undo/reset costs only what was reserved (no full clears per generator call).
//
// A path is given as its start state plus the L states after it; step t
// (t = 0..L-1) is the transition into path[t]. Layer t holds the claims of
// step t; when the rule needs departures, layer L+t holds those.
#include <cstdint>
#include <span>
#include <vector>

#include "mawpf/model/motion_model.hpp"
#include "mawpf/model/state.hpp"
#include "mawpf/model/step_footprint.hpp"
#include "mawpf/util/zeroed_array.hpp"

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
    return rule_.collides(model_->footprint(from, to), Layer{this, t});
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
      model_->footprint(prev, cur).for_each_swept(f);
      prev = cur;
    }
  }

 private:
  // Step t of the reservation as CollisionRule's index. Reserved paths never
  // collide with each other, so every cell has at most one claimer.
  struct Layer {
    const HorizonReservation* r;
    int t;
    bool claimed(int cell) const { return r->layers_[r->claim_at(t, cell)] != 0; }
    int departer(int cell) const {
      const std::int32_t j = r->layers_[r->departure_at(t, cell)];
      return j != 0 ? j - 1 : CollisionRule::kNone;
    }
    bool claims(int agent, int cell) const { return r->layers_[r->claim_at(t, cell)] == agent + 1; }
  };

  void set(std::size_t at, int agent) {
    layers_[at] = agent + 1;
    touched_.push_back(static_cast<std::uint32_t>(at));
  }
  std::size_t claim_at(int t, int cell) const { return static_cast<std::size_t>(t) * cells_ + cell; }
  std::size_t departure_at(int t, int cell) const {
    return static_cast<std::size_t>(horizon_ + t) * cells_ + cell;
  }

  const MotionModel* model_;
  int horizon_;
  int cells_;
  CollisionRule rule_;
  // L claim layers, then (if needed) L departure layers: agent + 1, 0 = free
  // (zero pages until used: util/zeroed_array.hpp).
  ZeroedArray<std::int32_t> layers_;
  std::vector<std::uint32_t> touched_;
};

}  // namespace mawpf
