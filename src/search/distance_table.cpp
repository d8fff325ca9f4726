#include "mawpf/search/distance_table.hpp"

#include <algorithm>
#include <cstdlib>
#include <new>

#include "mawpf/search/kinematic_bound.hpp"

namespace mawpf {

DistanceTable::DistanceTable(const MotionModel& model, const AgentState& goal, int exact_radius, int focus_cell)
    : model_(&model), goal_(goal) {
  allocate(exact_radius);
  start_search(goal.cell);
  const std::uint32_t g = model.index(goal);
  labels_.set(slot(g), 1);
  guided_ = radius_ == 0 && focus_cell >= 0 && guide_.start(model, focus_cell);
  labels_.set_slack(guided_ ? LabelStore::kGuidedSlack : LabelStore::kDefaultSlack);
  if (guided_) {
    guide_.seed(g, static_cast<std::uint32_t>(model.passable_index(goal.cell)));
  } else {
    frontier_.push_back(g);
  }
}

DistanceTable::DistanceTable(const MotionModel& model, AtRestIn goal) : model_(&model), goal_{goal.cell, 0, 0} {
  allocate(goal.exact_radius);
  start(goal);  // calloc'd labels are zero already: no fill, no pages touched
}

// Exact tables label every state of the dense index. Capped ones label only
// states within R steps, whose cells lie within R * Vmax moves of the goal
// (Manhattan): a diamond of cells around it, a small block from the heap
// (tens of KB at R = 8 instead of a byte per state of the map, and no fresh
// pages; half the square box around it that it replaced).
// A window larger than a quarter of the dense table (large R on a small map)
// is not worth it: the table is then dense, capped by the radius only.
void DistanceTable::allocate(int exact_radius) {
  radius_ = std::max(exact_radius, 0);
  const std::size_t reach = static_cast<std::size_t>(radius_) * model_->vmax();
  const std::size_t cells = 2 * reach * reach + 2 * reach + 1;
  const std::size_t window_states = cells * model_->states_per_cell();
  windowed_ = radius_ > 0 && 4 * window_states <= model_->num_states();
  size_ = windowed_ ? window_states : model_->num_states();
  if (windowed_) {
    const int r = static_cast<int>(reach);
    window_.reach = r;
    window_.row_begin.resize(2 * reach + 1);
    std::uint32_t begin = 0;
    for (int k = 0; k <= 2 * r; ++k) {
      window_.row_begin[k] = begin;
      begin += static_cast<std::uint32_t>(2 * (r - std::abs(k - r)) + 1);
    }
  }
  labels_.allocate(size_, model_->states_per_cell());
}

void DistanceTable::place_window(int goal_cell) {
  if (!windowed_) return;
  const Grid& grid = model_->grid();
  window_.cx = grid.x(goal_cell);
  window_.cy = grid.y(goal_cell);
}

std::size_t DistanceTable::slot(std::uint32_t index) const {
  if (!windowed_) return index;
  const int per_cell = model_->states_per_cell();
  const int cell = model_->cell_of_index(index);
  const Grid& grid = model_->grid();
  const int dx = grid.x(cell) - window_.cx, dy = grid.y(cell) - window_.cy;
  const int half = window_.reach - std::abs(dy);  // the row's cells: |dx| <= half
  if (half < 0 || std::abs(dx) > half) return LabelStore::kNone;
  const std::size_t at = window_.row_begin[dy + window_.reach] + static_cast<std::size_t>(dx + half);
  return at * per_cell + index % per_cell;
}

bool DistanceTable::known(std::uint32_t index) const {
  if (guided_) return guide_.closed(index);
  const std::size_t at = slot(index);
  return at != LabelStore::kNone && labels_.reached(at);
}

bool DistanceTable::labelled(const AgentState& s) const { return known(model_->index(s)); }

void DistanceTable::reset(AtRestIn goal) {
  if (std::max(goal.exact_radius, 0) != radius_) {
    allocate(goal.exact_radius);
  } else if (radius_ > 0 && !windowed_) {
    // Only states within R steps were labelled, so only cells within R * Vmax
    // moves of the old goal: clearing those beats a fill of the whole table
    // (memory bandwidth on the benchmark VM made the fill a tenth of a build).
    const int reach = radius_ * model_->vmax();
    for (std::size_t i = 0; i < cell_dist_.size(); ++i) {
      if (cell_dist_[i] <= reach) labels_.clear_cell(i);
    }
  } else {
    labels_.clear();
  }
  start(goal);
}

void DistanceTable::start_search(int goal_cell) {
  frontier_.clear();
  capped_ = false;
  place_window(goal_cell);
  if (radius_ > 0) cell_dist_.compute(*model_, goal_cell);
}

void DistanceTable::start(AtRestIn goal) {
  goal_ = AgentState{goal.cell, 0, 0};
  guided_ = false;
  start_search(goal.cell);
  for (int h = 0; h < model_->num_headings(); ++h) {
    const std::uint32_t g = model_->index(AgentState{goal.cell, static_cast<std::uint8_t>(h), 0});
    labels_.set(slot(g), 1);  // distance 0
    frontier_.push_back(g);
  }
}

void DistanceTable::expand_one() {
  if (guided_) {
    expand_guided();
    return;
  }
  const std::uint32_t current = frontier_.front();
  const std::uint16_t current_label = labels_.get(slot(current));
  // Labels are distance + 1, so the first state at distance R ends the search.
  // Expanded states are nearer than R, so their predecessors (one step, at
  // most Vmax cells) lie in the window.
  if (radius_ > 0 && current_label > radius_) {
    cap();
    return;
  }
  frontier_.pop_front();
  ++expansions_;
  const auto next_label = static_cast<std::uint16_t>(current_label + 1);
  model_->for_each_predecessor_index(current, [&](std::uint32_t prev, std::uint32_t) {
    const std::size_t at = slot(prev);
    if (labels_.reached(at)) return;
    labels_.set_unreached(at, next_label);
    frontier_.push_back(prev);
  });
  if (frontier_.empty()) frontier_.shrink_to_fit();
}

// The same transitions as expand_one, in A* order: a predecessor is
// (re)labelled when this is a shorter way to it (it may be open with a longer one).
void DistanceTable::expand_guided() {
  const std::uint32_t current = guide_.pop();
  if (current == GuidedFrontier::kNone) {
    // Complete: every label is final and unlabelled states are unreachable,
    // as in a complete breadth-first table, which answers from the labels alone.
    guide_.release();
    guided_ = false;
    return;
  }
  guide_.close(current);
  ++expansions_;
  const std::uint16_t next_label = static_cast<std::uint16_t>(labels_.get(current) + 1);
  model_->for_each_predecessor_index(current, [&](std::uint32_t prev, std::uint32_t passable) {
    // Dense: the cell slot is the passable index. Closed ones have their least label.
    if (!labels_.lower(prev, passable, next_label)) return;
    guide_.push(prev, passable, next_label - 1);
  });
}

std::uint16_t DistanceTable::get_index(std::uint32_t index) {
  if (guided_) {
    // The search may complete here (expand_guided releases the open list and
    // leaves the labels final): then the labels below answer.
    while (guided_ && !guide_.closed(index)) expand_guided();
    if (guided_) return static_cast<std::uint16_t>(labels_.get(index) - 1);
  }
  if (radius_ == 0) {
    // Distances are final once assigned (BFS layers), so stop as soon as set.
    while (!labels_.reached(index) && !is_complete()) expand_one();
    return labels_.reached(index) ? static_cast<std::uint16_t>(labels_.get(index) - 1) : kUnreachable;
  }
  // Capped: states farther than R * Vmax cells are beyond R steps, estimated
  // without touching the labels (the common case for agents far from goal).
  const std::uint32_t passable = index / static_cast<std::uint32_t>(model_->states_per_cell());
  const int cells = cell_dist_[passable];
  if (cells > radius_ * model_->vmax()) {
    if (!is_complete()) complete();  // the estimate's offset comes from the cap
    // Not capped: searched to the end before R, so a farther state is unreachable.
    return capped_ ? estimate_at(index, passable, cells) : kUnreachable;
  }
  const std::size_t at = slot(index);
  if (at == LabelStore::kNone) return capped_ ? estimate(index) : kUnreachable;  // cannot happen within R * Vmax
  while (!labels_.reached(at) && !is_complete()) expand_one();
  if (!labels_.reached(at)) return capped_ ? estimate(index) : kUnreachable;
  return static_cast<std::uint16_t>(labels_.get(at) - 1);
}

// The frontier holds exactly the states at distance R (none of them expanded
// yet): the estimate beyond starts at the nearest cell among them.
void DistanceTable::cap() {
  const auto per_cell = static_cast<std::uint32_t>(model_->states_per_cell());
  if (lanes_) lane_dist_.compute(*model_, goal_.cell, lanes_, lane_costs_);
  const CellDistances& cells = far_cells();
  int lo = kUnreachable;
  for (std::uint32_t s : frontier_) lo = std::min<int>(lo, cells[s / per_cell]);
  far_offset_ = lo;
  capped_ = true;
  frontier_.clear();
  frontier_.shrink_to_fit();
}

// Beyond the exact radius: R + 1 + 3 per cell of 4-connected distance (with
// lanes: lane-weighted distance) beyond the nearest cell at distance R, + 0
// when driving towards the goal (next cell ahead is nearer), + 1 at rest
// facing it, + 2 otherwise. Only the order of an agent's candidates matters
// to PIBT, and a unit finer than a step keeps that order strict: with
// cells / Vmax two cells tie, and the tie goes to the path with fewer moves
// (it stopped), which cost throughput in a test.
std::uint16_t DistanceTable::estimate(std::uint32_t index) const {
  const std::uint32_t passable = index / static_cast<std::uint32_t>(model_->states_per_cell());
  return estimate_at(index, passable, cell_dist_[passable]);
}

// Without AgentState decoding (divisions) where it can: PIBT ranks about a
// hundred last states per call this way (2,000 agents on warehouse-20-40-10-2-2).
std::uint16_t DistanceTable::estimate_at(std::uint32_t index, std::uint32_t passable, int cells) const {
  // Unreachable exactly when the full search says so: another component, or
  // a dead end (no free stop path); from any other state the agent can stop,
  // turn on the spot and drive cell by cell.
  if (cells == kUnreachable) return kUnreachable;
  const std::uint32_t local = index - passable * static_cast<std::uint32_t>(model_->states_per_cell());
  const MotionModel::LocalSlot& slot = model_->local_slot(local);
  const AgentState s{model_->cell_of_passable(passable), slot.heading, slot.speed};
  if (s.speed > 0 && !model_->stop_path_is_free(s)) return kUnreachable;
  if (far_bound_ != nullptr) {  // not labelled within R: at least R + 1 steps
    const int bound = std::max(radius_ + 1, (*far_bound_)(s, cells, goal_));
    return static_cast<std::uint16_t>(std::min(bound, kUnreachable - 1));
  }
  const CellDistances& far = far_cells();
  const int far_distance = lanes_ ? lane_dist_[passable] : cells;
  int rank = 2;
  if (slot.direction >= 0) {
    const std::uint32_t ahead = model_->passable_neighbours(passable)[slot.direction];
    if (ahead != MotionModel::kNoNeighbour && far[ahead] < far_distance) rank = s.speed > 0 ? 0 : 1;
  }
  const int d = radius_ + 1 + 3 * std::max(far_distance - far_offset_, 0) + rank;
  return static_cast<std::uint16_t>(std::min(d, kUnreachable - 1));
}

std::uint16_t DistanceTable::get(const AgentState& s) {
  if (!model_->is_valid_state(s)) return kUnreachable;
  return get_index(model_->index(s));
}

// The searches with a deadline in view: expand while `more()` holds,
// looking at the deadline every kDeadlineStride expansions; false when it
// passed first.
template <class More>
bool DistanceTable::expand_within(More more, const Deadline& deadline) {
  while (more()) {
    if (deadline.expired()) return false;
    for (int k = 0; k < kDeadlineStride && more(); ++k) expand_one();
  }
  return true;
}

std::optional<std::uint16_t> DistanceTable::get_within(const AgentState& s, const Deadline& deadline) {
  if (!model_->is_valid_state(s)) return kUnreachable;
  const std::uint32_t index = model_->index(s);
  // Capped tables: a start outside the window still needs the cap (offset).
  if (!expand_within([&] { return !known(index) && !is_complete(); }, deadline)) return std::nullopt;
  return get_index(index);
}

bool DistanceTable::label_within(int distance, const Deadline& deadline) {
  // The frontier front has the least distance (BFS): expanding every state
  // nearer than `distance` labels every state at `distance`.
  if (guided_) return expand_within([&] { return !is_complete() && guide_.front_f() <= distance; }, deadline);
  return expand_within([&] { return !is_complete() && labels_.get(slot(frontier_.front())) <= distance; }, deadline);
}

void DistanceTable::complete() {
  while (!is_complete()) expand_one();
}

bool DistanceTable::complete_within(const Deadline& deadline) {
  return expand_within([&] { return !is_complete(); }, deadline);
}

std::size_t DistanceTable::bytes() const {
  return labels_.bytes() + frontier_.size() * sizeof(std::uint32_t) + cell_dist_.bytes() +
         lane_dist_.bytes() + (guided_ ? guide_.bytes() : 0);
}

int resolve_exact_radius(int requested, const MotionModel& model, int agents, std::size_t auto_work,
                         int auto_radius) {
  if (requested >= 0) return requested;
  return agent_states(model, agents) > auto_work ? auto_radius : 0;
}

}  // namespace mawpf
