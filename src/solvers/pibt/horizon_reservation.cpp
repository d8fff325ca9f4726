#include "solvers/pibt/horizon_reservation.hpp"

#include <stdexcept>

namespace mawpf {

HorizonReservation::HorizonReservation(const MotionModel& model, int horizon)
    : model_(&model), horizon_(horizon), cells_(model.grid().num_cells()), rule_(model.params()) {
  if (horizon < 1) throw std::invalid_argument("horizon must be positive");
  const std::size_t layers = static_cast<std::size_t>(rule_.needs_departures() ? 2 * horizon : horizon);
  layers_ = ZeroedArray<std::int32_t>(layers * static_cast<std::size_t>(cells_));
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
    rule_.for_each_claim(
        model_->footprint(prev, cur), [&](int c) { set(claim_at(t, c), agent); },
        [&](int c) { set(departure_at(t, c), agent); });
    prev = cur;
  }
}

void HorizonReservation::undo(std::size_t mark) {
  while (touched_.size() > mark) {
    layers_[touched_.back()] = 0;
    touched_.pop_back();
  }
}

}  // namespace mawpf
