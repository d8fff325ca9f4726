#include "mawpf/search/reservation_table.hpp"

#include <algorithm>

namespace mawpf {

ReservationTable::ReservationTable(const MotionModel& model)
    : model_(&model),
      holds_(model.grid().num_cells()),
      last_step_(model.grid().num_cells(), -1) {}

void ReservationTable::clear() {
  slots_.clear();
  std::fill(holds_.begin(), holds_.end(), Hold{});
  std::fill(last_step_.begin(), last_step_.end(), -1);
  entries_per_step_.clear();
  hold_starts_.clear();
}

const ReservationTable::CellSlots* ReservationTable::find(int t, int cell) const {
  // Most queries are past a cell's last use: answer those without hashing.
  if (t > last_step_[cell]) return nullptr;
  const auto it = slots_.find(key(t, cell));
  return it == slots_.end() ? nullptr : &it->second;
}

void ReservationTable::update_slot(int agent, int t, int cell, bool entered, int delta) {
  const std::uint64_t k = key(t, cell);
  CellSlots& cs = slots_[k];
  Slot& slot = entered ? cs.entered : cs.departed;
  slot.count += delta;
  slot.agent_sum += static_cast<std::int64_t>(delta) * agent;
  if (static_cast<int>(entries_per_step_.size()) <= t) entries_per_step_.resize(t + 1, 0);
  entries_per_step_[t] += delta;
  if (delta > 0) {
    last_step_[cell] = std::max(last_step_[cell], t);
    return;
  }
  if (!cs.empty()) return;
  slots_.erase(k);
  // The cell's last use may have been this slot: look further back for one.
  if (last_step_[cell] == t) {
    int s = t - 1;
    while (s >= 0 && find(s, cell) == nullptr) --s;
    last_step_[cell] = s;
  }
  while (!entries_per_step_.empty() && entries_per_step_.back() == 0) entries_per_step_.pop_back();
}

void ReservationTable::update_step(int agent, int t, const AgentState& from, const AgentState& to,
                                   int delta) {
  if (from.cell == to.cell) {
    update_slot(agent, t, from.cell, /*entered=*/true, delta);
    return;
  }
  model_->for_each_swept_cell(from.cell, to.cell, [&](int c) {
    update_slot(agent, t, c, /*entered=*/c != from.cell, delta);
  });
}

void ReservationTable::set_hold(int agent, int cell, int from, bool add) {
  if (add) {
    holds_[cell] = Hold{agent, from};
    hold_starts_.push_back(from);
    return;
  }
  if (holds_[cell].agent != agent) return;
  holds_[cell] = Hold{};
  const auto it = std::find(hold_starts_.begin(), hold_starts_.end(), from);
  if (it != hold_starts_.end()) hold_starts_.erase(it);
}

void ReservationTable::reserve_path(int agent, const Path& path) {
  if (path.empty()) return;
  for (std::size_t t = 0; t + 1 < path.size(); ++t) {
    update_step(agent, static_cast<int>(t), path[t], path[t + 1], +1);
  }
  set_hold(agent, path.back().cell, static_cast<int>(path.size()) - 1, true);
}

void ReservationTable::remove_path(int agent, const Path& path) {
  if (path.empty()) return;
  for (std::size_t t = 0; t + 1 < path.size(); ++t) {
    update_step(agent, static_cast<int>(t), path[t], path[t + 1], -1);
  }
  set_hold(agent, path.back().cell, static_cast<int>(path.size()) - 1, false);
}

template <class F>
void ReservationTable::visit_conflicts(int agent, int t, const AgentState& from,
                                       const AgentState& to, F&& on_conflict) const {
  const bool allow = model_->params().follower == FollowerMode::kAllow;
  const bool moved = from.cell != to.cell;
  bool go_on = true;
  model_->for_each_swept_cell(from.cell, to.cell, [&](int c) {
    if (!go_on) return;
    // Allow mode compares Entered sets only: the start cell of a move is not
    // entered, so another agent may enter it (following).
    if (allow && moved && c == from.cell) return;
    const CellSlots* cs = find(t, c);
    bool hit = held_by_other(agent, t, c);
    if (cs != nullptr) {
      hit = hit || cs->entered.used_by_other(agent) || (!allow && cs->departed.used_by_other(agent));
    }
    if (hit) go_on = on_conflict();
    if (!go_on || !allow || !moved || cs == nullptr || !cs->departed.used_by_other(agent)) return;
    // Swap: an agent j departs from c (c in Entered_i) and enters our start.
    const CellSlots* back = find(t, from.cell);
    if (back == nullptr || !back->entered.used_by_other(agent)) return;
    const int j = cs->departed.single_other(agent), k = back->entered.single_other(agent);
    // With several users in a slot the owners are unknown: count it (conservative).
    if (j < 0 || k < 0 || j == k) go_on = on_conflict();
  });
}

bool ReservationTable::is_step_free(int agent, int t, const AgentState& from,
                                    const AgentState& to) const {
  bool free = true;
  visit_conflicts(agent, t, from, to, [&] {
    free = false;
    return false;
  });
  return free;
}

int ReservationTable::count_conflicts(int agent, int t, const AgentState& from,
                                      const AgentState& to) const {
  int count = 0;
  visit_conflicts(agent, t, from, to, [&] {
    ++count;
    return true;
  });
  return count;
}

int ReservationTable::last_reserved_step(int cell) const { return last_step_[cell]; }

int ReservationTable::earliest_hold_time(int agent, int cell) const {
  const Hold& h = holds_[cell];
  if (h.agent >= 0 && h.agent != agent) return kNever;
  return last_step_[cell] + 1;
}

int ReservationTable::max_time() const {
  int latest = static_cast<int>(entries_per_step_.size()) - 1;
  for (int from : hold_starts_) latest = std::max(latest, from);
  return latest;
}

}  // namespace mawpf
