#include "mawpf/search/distance_table.hpp"

#include <algorithm>
#include <new>

#include "search/index_threads.hpp"

namespace mawpf {

namespace {
// 4-connected moves over passable cells to `goal`, per passable index
// (kUnreachable outside its component): the far-field estimate of capped
// goal tables.
// `queue` is the (empty) frontier deque of the table: its small blocks come
// from the heap, where a vector of all cells would be a fresh mapping per table.
void cell_bfs(const MotionModel& model, int goal, std::vector<std::uint16_t>& dist,
              std::deque<std::uint32_t>& queue) {
  const int passable = static_cast<int>(model.num_states() / model.states_per_cell());
  dist.assign(passable, DistanceTable::kUnreachable);
  dist[model.passable_index(goal)] = 0;
  queue.push_back(static_cast<std::uint32_t>(goal));
  while (!queue.empty()) {
    const int c = static_cast<int>(queue.front());
    queue.pop_front();
    const std::uint16_t next = static_cast<std::uint16_t>(dist[model.passable_index(c)] + 1);
    for (int d = 0; d < 4; ++d) {
      if (model.free_run(c, d) < 1) continue;
      const int n = c + model.delta(d);
      std::uint16_t& slot = dist[model.passable_index(n)];
      if (slot != DistanceTable::kUnreachable) continue;
      slot = next;
      queue.push_back(static_cast<std::uint32_t>(n));
    }
  }
}
}  // namespace

DistanceTable::DistanceTable(const MotionModel& model, const AgentState& goal)
    : model_(&model),
      goal_(goal),
      label_(static_cast<std::uint16_t*>(std::calloc(model.num_states(), sizeof(std::uint16_t)))),
      size_(model.num_states()) {
  if (!label_) throw std::bad_alloc();
  const std::uint32_t g = model.index(goal);
  label_[g] = 1;
  frontier_.push_back(g);
}

DistanceTable::DistanceTable(const MotionModel& model, AtRestIn goal)
    : model_(&model),
      goal_{goal.cell, 0, 0},
      label_(static_cast<std::uint16_t*>(std::calloc(model.num_states(), sizeof(std::uint16_t)))),
      size_(model.num_states()) {
  if (!label_) throw std::bad_alloc();
  start(goal);  // calloc'd labels are zero already: no fill, no pages touched
}

void DistanceTable::reset(AtRestIn goal) {
  if (radius_ > 0) {
    // Only states within R steps were labelled, so only cells within R * Vmax
    // moves of the old goal: clearing those beats a fill of the whole table
    // (memory bandwidth on the benchmark VM made the fill a tenth of a build).
    const int per_cell = model_->states_per_cell();
    const int reach = radius_ * model_->vmax();
    for (std::size_t i = 0; i < cell_dist_.size(); ++i) {
      if (cell_dist_[i] <= reach) std::fill_n(label_.get() + i * per_cell, per_cell, std::uint16_t{0});
    }
  } else {
    std::fill(label_.get(), label_.get() + size_, std::uint16_t{0});
  }
  start(goal);
}

void DistanceTable::start(AtRestIn goal) {
  goal_ = AgentState{goal.cell, 0, 0};
  frontier_.clear();
  radius_ = std::max(goal.exact_radius, 0);
  capped_ = false;
  if (radius_ > 0) cell_bfs(*model_, goal.cell, cell_dist_, frontier_);
  for (int h = 0; h < model_->num_headings(); ++h) {
    const std::uint32_t g = model_->index(AgentState{goal.cell, static_cast<std::uint8_t>(h), 0});
    label_[g] = 1;  // distance 0
    frontier_.push_back(g);
  }
}

void DistanceTable::expand_one() {
  const std::uint32_t current = frontier_.front();
  // Labels are distance + 1, so the first state at distance R ends the search.
  if (radius_ > 0 && label_[current] > radius_) {
    cap();
    return;
  }
  frontier_.pop_front();
  const auto next_label = static_cast<std::uint16_t>(label_[current] + 1);
  // The hot loop of every table: predecessors straight from the dense index,
  // without building AgentStates (same transitions as for_each_predecessor).
  const int per_cell = model_->states_per_cell();
  const int cell = model_->cell_of_index(current);
  for (const Primitive& p : model_->reverse_primitives_of_local(static_cast<int>(current % per_cell))) {
    int from_cell = cell;
    if (p.move > 0) {
      if (model_->free_run(cell, (p.direction + 2) & 3) < p.move) continue;
      from_cell -= p.move * model_->delta(p.direction);
    }
    const std::uint32_t prev = static_cast<std::uint32_t>(model_->passable_index(from_cell)) * per_cell + p.local;
    if (label_[prev] != 0) continue;
    label_[prev] = next_label;
    frontier_.push_back(prev);
  }
  if (frontier_.empty()) frontier_.shrink_to_fit();
}

std::uint16_t DistanceTable::get_index(std::uint32_t index) {
  // Distances are final once assigned (BFS layers), so stop as soon as set.
  while (label_[index] == 0 && !is_complete()) expand_one();
  if (label_[index] == 0) return capped_ ? estimate(index) : kUnreachable;
  return static_cast<std::uint16_t>(label_[index] - 1);
}

// The frontier holds exactly the states at distance R (none of them expanded
// yet): the estimate beyond starts at the nearest cell among them.
void DistanceTable::cap() {
  const auto per_cell = static_cast<std::uint32_t>(model_->states_per_cell());
  int lo = kUnreachable;
  for (std::uint32_t s : frontier_) lo = std::min<int>(lo, cell_dist_[s / per_cell]);
  far_offset_ = lo;
  capped_ = true;
  frontier_.clear();
  frontier_.shrink_to_fit();
}

// Beyond the exact radius: R + 1 + 3 per cell of 4-connected distance beyond
// the nearest cell at distance R, + 0 when driving towards the goal (next cell
// ahead is nearer), + 1 at rest facing it, + 2 otherwise. Only the order of an
// agent's candidates matters to PIBT, and a unit finer than a step keeps that
// order strict: with cells / Vmax two cells tie, and the tie goes to the path
// with fewer moves (it stopped), which cost throughput in a test.
std::uint16_t DistanceTable::estimate(std::uint32_t index) const {
  const int dc = cell_dist_[index / static_cast<std::uint32_t>(model_->states_per_cell())];
  // Unreachable exactly when the full search says so: another component, or
  // a dead end (no free stop path); from any other state the agent can stop,
  // turn on the spot and drive cell by cell.
  if (dc == kUnreachable) return kUnreachable;
  const AgentState s = model_->state_at(index);
  if (s.speed > 0 && !model_->stop_path_is_free(s)) return kUnreachable;
  int rank = 2;
  if (model_->is_cardinal(s.heading)) {
    const int dir = model_->params().direction(s.heading);
    if (model_->free_run(s.cell, dir) > 0 &&
        cell_dist_[model_->passable_index(s.cell + model_->delta(dir))] < dc) {
      rank = s.speed > 0 ? 0 : 1;
    }
  }
  const int d = radius_ + 1 + 3 * std::max(dc - far_offset_, 0) + rank;
  return static_cast<std::uint16_t>(std::min(d, kUnreachable - 1));
}

std::uint16_t DistanceTable::get(const AgentState& s) {
  if (!model_->is_valid_state(s)) return kUnreachable;
  return get_index(model_->index(s));
}

std::optional<std::uint16_t> DistanceTable::get_within(const AgentState& s, const Deadline& deadline) {
  if (!model_->is_valid_state(s)) return kUnreachable;
  const std::uint32_t index = model_->index(s);
  while (label_[index] == 0 && !is_complete()) {
    if (deadline.expired()) return std::nullopt;
    for (int k = 0; k < kDeadlineStride && label_[index] == 0 && !is_complete(); ++k) expand_one();
  }
  return get_index(index);
}

void DistanceTable::complete() {
  while (!is_complete()) expand_one();
}

std::size_t DistanceTable::bytes() const {
  return size_ * sizeof(std::uint16_t) + frontier_.size() * sizeof(std::uint32_t) +
         cell_dist_.capacity() * sizeof(std::uint16_t);
}

DistanceTables::DistanceTables(const Instance& instance)
    : instance_(&instance), tables_(instance.num_agents()) {}

DistanceTable& DistanceTables::agent(int i) {
  if (!tables_[i]) tables_[i] = std::make_shared<DistanceTable>(*instance_->model, instance_->goals[i]);
  return *tables_[i];
}

std::vector<int> DistanceTables::start_distances() {
  std::vector<int> out;
  for (int i = 0; i < instance_->num_agents(); ++i) out.push_back(get(i, instance_->starts[i]));
  return out;
}

long long DistanceTables::lower_bound() {
  long long sum = 0;
  for (int d : start_distances()) sum += d;
  return sum;
}

void DistanceTables::warm_up(int threads, const Deadline& deadline) {
  // Each index is taken by one thread only, so tables_[i] is written by one thread.
  for_each_index_on_threads(
      instance_->num_agents(), threads,
      [&](int i) {
        if (!tables_[i]) tables_[i] = std::make_shared<DistanceTable>(*instance_->model, instance_->goals[i]);
        tables_[i]->get_within(instance_->starts[i], deadline);
      },
      [&] { return !deadline.expired(); });
}

std::vector<int> start_distances_low_memory(const Instance& instance, int threads) {
  std::vector<int> distances(instance.num_agents(), 0);
  for_each_index_on_threads(
      instance.num_agents(), threads,
      [&](int i) {
        DistanceTable table(*instance.model, instance.goals[i]);
        distances[i] = table.get(instance.starts[i]);
      },
      [] { return true; });
  return distances;
}

std::size_t DistanceTables::bytes() const {
  std::size_t total = 0;
  for (const auto& t : tables_) total += t ? t->bytes() : 0;
  return total;
}

}  // namespace mawpf
