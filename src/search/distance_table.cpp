#include "mawpf/search/distance_table.hpp"

#include <algorithm>
#include <new>

#include "search/index_threads.hpp"

namespace mawpf {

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
  reset(goal);
}

void DistanceTable::reset(AtRestIn goal) {
  goal_ = AgentState{goal.cell, 0, 0};
  std::fill(label_.get(), label_.get() + size_, std::uint16_t{0});
  frontier_.clear();
  for (int h = 0; h < model_->num_headings(); ++h) {
    const std::uint32_t g = model_->index(AgentState{goal.cell, static_cast<std::uint8_t>(h), 0});
    label_[g] = 1;  // distance 0
    frontier_.push_back(g);
  }
}

void DistanceTable::expand_one() {
  const std::uint32_t current = frontier_.front();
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
  return label_[index] == 0 ? kUnreachable : static_cast<std::uint16_t>(label_[index] - 1);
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
  return label_[index] == 0 ? kUnreachable : static_cast<std::uint16_t>(label_[index] - 1);
}

void DistanceTable::complete() {
  while (!is_complete()) expand_one();
}

std::size_t DistanceTable::bytes() const {
  return size_ * sizeof(std::uint16_t) + frontier_.size() * sizeof(std::uint32_t);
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
