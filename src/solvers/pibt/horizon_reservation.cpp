#include "solvers/pibt/horizon_reservation.hpp"

#include <new>
#include <stdexcept>

namespace mawpf {

HorizonReservation::HorizonReservation(const MotionModel& model, int horizon)
    : model_(&model),
      horizon_(horizon),
      cells_(model.grid().num_cells()),
      allow_(model.params().follower == FollowerMode::kAllow) {
  if (horizon < 1) throw std::invalid_argument("horizon must be positive");
  const std::size_t layers = static_cast<std::size_t>(allow_ ? 2 * horizon : horizon);
  layers_.reset(static_cast<std::int32_t*>(std::calloc(layers * cells_, sizeof(std::int32_t))));
  if (!layers_) throw std::bad_alloc();
}

bool HorizonReservation::step_collides_forbid(int t, const AgentState& from) const {
  bool hit = false;
  sweep(from, [&](int c) { hit = hit || at_slot(occupied_at(t, c)) >= 0; });
  return hit;
}

bool HorizonReservation::step_collides_allow(int t, const AgentState& from, const AgentState& to) const {
  bool hit = false;
  const bool moved = from.cell != to.cell;
  entered(from, to, [&](int c) {
    if (hit) return;
    if (at_slot(occupied_at(t, c)) >= 0) {
      hit = true;  // both enter c
      return;
    }
    if (!moved) return;
    // Swap: the agent that starts at c enters our start cell.
    const std::int32_t j = at_slot(origin_at(t, c));
    hit = j >= 0 && at_slot(occupied_at(t, from.cell)) == j;
  });
  return hit;
}

bool HorizonReservation::collides(const AgentState& start, std::span<const AgentState> path,
                                  int steps) const {
  const int n = steps < 0 ? static_cast<int>(path.size()) : steps;
  AgentState prev = start;
  for (int t = 0; t < n; ++t) {
    const AgentState& cur = path[t];
    if (step_collides(t, prev, cur)) return true;
    prev = cur;
  }
  return false;
}

void HorizonReservation::reserve(int agent, const AgentState& start, std::span<const AgentState> path,
                                 int steps) {
  const int n = steps < 0 ? static_cast<int>(path.size()) : steps;
  AgentState prev = start;
  for (int t = 0; t < n; ++t) {
    const AgentState& cur = path[t];
    if (allow_) {
      entered(prev, cur, [&](int c) { set(occupied_at(t, c), agent); });
      set(origin_at(t, prev.cell), agent);
    } else {
      sweep(prev, [&](int c) { set(occupied_at(t, c), agent); });
    }
    prev = cur;
  }
}

void HorizonReservation::undo(std::size_t mark) {
  while (touched_.size() > mark) {
    layers_[touched_.back()] = 0;  // free (~-1)
    touched_.pop_back();
  }
}

}  // namespace mawpf
