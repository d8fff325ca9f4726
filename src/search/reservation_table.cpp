#include "mawpf/search/reservation_table.hpp"

#include <algorithm>
#include <cstring>
#include <iterator>

namespace mawpf {

namespace {

// The first entry of a cell's step-sorted line at step t or later.
template <class Line>
auto first_at_or_after(Line& line, int t) {
  return std::lower_bound(line.begin(), line.end(), t,
                          [](const auto& entry, int step) { return entry.t < step; });
}

}  // namespace

ReservationTable::ReservationTable(const MotionModel& model)
    : model_(&model),
      rule_(model.params()),
      num_cells_(model.grid().num_cells()),
      holds_(static_cast<std::size_t>(model.grid().num_cells())),
      last_step_plus_one_(static_cast<std::size_t>(model.grid().num_cells())) {
  const std::size_t steps = kDenseBytes / (sizeof(CellSlots) * std::max(1, num_cells_));
  // A few dense steps would not pay for the branch: large maps use the hash map only.
  dense_steps_ = steps < 16 ? 0 : static_cast<int>(std::min<std::size_t>(steps, 1 << 20));
}

void ReservationTable::clear() {
  for (std::vector<TimedSlots>& line : timelines_) line.clear();
  sparse_entries_ = 0;
  if (dense_rows_used_ > 0) {
    std::memset(static_cast<void*>(&dense_[0]), 0,
                static_cast<std::size_t>(dense_rows_used_) * num_cells_ * sizeof(CellSlots));
  }
  dense_rows_used_ = 0;
  dense_entries_ = 0;
  holds_.fill_zero();
  last_step_plus_one_.fill_zero();
  entries_per_step_.clear();
  hold_starts_.clear();
}

const ReservationTable::CellSlots* ReservationTable::find(int t, int cell) const {
  // Most queries are past a cell's last use: answer those without hashing.
  if (t > last_step(cell)) return nullptr;
  if (t < dense_steps_) {
    if (t >= dense_rows_used_) return nullptr;
    const CellSlots& cs = dense_[static_cast<std::size_t>(t) * num_cells_ + cell];
    return cs.empty() ? nullptr : &cs;
  }
  if (timelines_.empty()) return nullptr;
  const std::vector<TimedSlots>& line = timelines_[cell];
  const auto it = first_at_or_after(line, t);
  return it != line.end() && it->t == t ? &it->slots : nullptr;
}

ReservationTable::CellSlots& ReservationTable::slot_for_update(int t, int cell) {
  if (t >= dense_steps_) {
    if (timelines_.empty()) timelines_.resize(static_cast<std::size_t>(num_cells_));
    std::vector<TimedSlots>& line = timelines_[cell];
    auto it = first_at_or_after(line, t);
    if (it == line.end() || it->t != t) {
      it = line.insert(it, TimedSlots{t, CellSlots{}});
      ++sparse_entries_;
    }
    return it->slots;
  }
  if (dense_.size() == 0) dense_ = ZeroedArray<CellSlots>(static_cast<std::size_t>(dense_steps_) * num_cells_);
  dense_rows_used_ = std::max(dense_rows_used_, t + 1);
  return dense_[static_cast<std::size_t>(t) * num_cells_ + cell];
}

void ReservationTable::update_slot(int agent, int t, int cell, bool claimed, int delta) {
  CellSlots& cs = slot_for_update(t, cell);
  const bool was_empty = cs.empty();
  Slot& slot = claimed ? cs.claimed : cs.departed;
  slot.count += delta;
  slot.agent_sum += static_cast<std::int64_t>(delta) * agent;
  if (static_cast<int>(entries_per_step_.size()) <= t) entries_per_step_.resize(t + 1, 0);
  entries_per_step_[t] += delta;
  const bool dense = t < dense_steps_;
  if (delta > 0) {
    if (dense && was_empty) ++dense_entries_;
    set_last_step(cell, std::max(last_step(cell), t));
    return;
  }
  if (!cs.empty()) return;
  if (dense) {
    --dense_entries_;
  } else {
    erase_sparse(t, cell);
  }
  // The cell's last use may have been this slot: look further back for one.
  if (last_step(cell) == t) set_last_step(cell, previous_use(cell, t));
  while (!entries_per_step_.empty() && entries_per_step_.back() == 0) entries_per_step_.pop_back();
}

void ReservationTable::erase_sparse(int t, int cell) {
  std::vector<TimedSlots>& line = timelines_[cell];
  const auto it = first_at_or_after(line, t);
  if (it == line.end() || it->t != t) return;
  line.erase(it);
  --sparse_entries_;
}

int ReservationTable::previous_use(int cell, int t) const {
  // Every sparse step lies above every dense one.
  if (!timelines_.empty()) {
    const std::vector<TimedSlots>& line = timelines_[cell];
    const auto it = first_at_or_after(line, t);
    if (it != line.begin()) return std::prev(it)->t;
  }
  int s = std::min(t, dense_steps_) - 1;
  while (s >= 0 && find(s, cell) == nullptr) --s;
  return s;
}

void ReservationTable::update_step(int agent, int t, const AgentState& from, const AgentState& to,
                                   int delta) {
  rule_.for_each_claim(
      model_->footprint(from, to), [&](int c) { update_slot(agent, t, c, /*claimed=*/true, delta); },
      [&](int c) { update_slot(agent, t, c, /*claimed=*/false, delta); });
}

void ReservationTable::set_hold(int agent, int cell, int from, bool add) {
  if (add) {
    holds_[cell] = Hold{agent + 1, from};
    hold_starts_.push_back(from);
    return;
  }
  if (holds_[cell].agent_plus_one != agent + 1) return;
  holds_[cell] = Hold{0, 0};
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

// The table as CollisionRule's index for one agent and step: the other
// agents' claims, departures and goal-holds. Remembers the last slot looked
// up, as the rule asks about the same cell twice in a row.
class ReservationTable::View {
 public:
  View(const ReservationTable& table, int agent, int t) : table_(&table), agent_(agent), t_(t) {}

  bool claimed(int cell) const {
    if (table_->held_by_other(agent_, t_, cell)) return true;
    const CellSlots* cs = slots(cell);
    return cs != nullptr && cs->claimed.used_by_other(agent_);
  }
  int departer(int cell) const {
    const CellSlots* cs = slots(cell);
    if (cs == nullptr || !cs->departed.used_by_other(agent_)) return CollisionRule::kNone;
    const int j = cs->departed.single_other(agent_);
    return j < 0 ? CollisionRule::kSeveral : j;
  }
  // Goal-holds never depart, so they take no part in a swap: slots only.
  bool claims(int agent, int cell) const {
    const CellSlots* cs = slots(cell);
    if (cs == nullptr || !cs->claimed.used_by_other(agent_)) return false;
    const int k = cs->claimed.single_other(agent_);
    // With several users in a slot the owners are unknown: conservative.
    return agent == CollisionRule::kSeveral || k < 0 || k == agent;
  }

 private:
  const CellSlots* slots(int cell) const {
    if (cell != cached_cell_) {
      cached_cell_ = cell;
      cached_ = table_->find(t_, cell);
    }
    return cached_;
  }

  const ReservationTable* table_;
  int agent_, t_;
  mutable int cached_cell_ = -1;
  mutable const CellSlots* cached_ = nullptr;
};

bool ReservationTable::is_step_free(int agent, int t, const AgentState& from,
                                    const AgentState& to) const {
  return !rule_.collides(model_->footprint(from, to), View(*this, agent, t));
}

int ReservationTable::count_conflicts(int agent, int t, const AgentState& from,
                                      const AgentState& to) const {
  int count = 0;
  rule_.visit_collisions(model_->footprint(from, to), View(*this, agent, t), [&] {
    ++count;
    return true;
  });
  return count;
}

int ReservationTable::last_reserved_step(int cell) const { return last_step(cell); }

bool ReservationTable::path_fits(int agent, const Path& path) const {
  for (std::size_t t = 0; t + 1 < path.size(); ++t) {
    if (!is_step_free(agent, static_cast<int>(t), path[t], path[t + 1])) return false;
  }
  return earliest_hold_time(agent, path.back().cell) <= static_cast<int>(path.size()) - 1;
}

int ReservationTable::earliest_hold_time(int agent, int cell) const {
  const Hold& h = holds_[cell];
  if (h.agent_plus_one > 0 && h.agent_plus_one != agent + 1) return kNever;
  return last_step(cell) + 1;
}

int ReservationTable::max_time() const {
  int latest = static_cast<int>(entries_per_step_.size()) - 1;
  for (int from : hold_starts_) latest = std::max(latest, from);
  return latest;
}

}  // namespace mawpf
