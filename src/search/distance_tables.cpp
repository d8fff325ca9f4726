// DistanceTables: one DistanceTable per agent, built on several threads.
#include <algorithm>

#include "mawpf/search/distance_table.hpp"
#include "mawpf/search/kinematic_bound.hpp"
#include "search/index_threads.hpp"

namespace mawpf {

DistanceTables::DistanceTables(const Instance& instance, int exact_radius, FarEstimate far,
                               bool guided)
    : instance_(&instance),
      radius_(std::max(exact_radius, 0)),
      guided_(guided),
      tables_(instance.num_agents()) {
  if (far == FarEstimate::kLowerBound)
    far_bound_ = std::make_shared<KinematicBound>(*instance.model);
}

std::shared_ptr<DistanceTable> DistanceTables::make(int i) const {
  const int focus = guided_ ? instance_->starts[i].cell : -1;
  auto table =
      std::make_shared<DistanceTable>(*instance_->model, instance_->goals[i], radius_, focus);
  table->set_far_bound(far_bound_.get());
  // Lanes shape PIBT's order estimate; a lower bound must stay admissible.
  if (!far_bound_) table->set_lanes(lanes_.get(), lane_costs_);
  return table;
}

void DistanceTables::set_provider(Provider provider, ReadyProbe ready) {
  provider_ = std::move(provider);
  ready_ = std::move(ready);
  own_.assign(ready_ ? tables_.size() : 0, 0);
}

DistanceTable& DistanceTables::agent(int i) {
  // The provider is asked for a missing table or, with a probe (own_ then
  // has a flag per agent), for one to replace a table of this agent's own.
  const bool replaceable = !tables_[i] || (!own_.empty() && own_[i]);
  if (replaceable && provider_ && (!ready_ || ready_(i))) {
    if (auto table = provider_(i)) {
      tables_[i] = std::move(table);
      if (!own_.empty()) own_[i] = 0;
    }
  }
  if (!tables_[i]) {
    tables_[i] = make(i);
    if (!own_.empty()) own_[i] = 1;
  }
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

void DistanceTables::warm_up(int threads, const Deadline& deadline,
                             const std::function<void()>& on_table, int margin) {
  // Each index is taken by one thread only, so tables_[i] is written by one thread.
  for_each_index_on_threads(
      instance_->num_agents(), threads,
      [&](int i) {
        if (!tables_[i]) tables_[i] = make(i);
        const std::optional<std::uint16_t> start =
            tables_[i]->get_within(instance_->starts[i], deadline);
        if (margin > 0 && start && *start != DistanceTable::kUnreachable) {
          tables_[i]->label_within(*start + margin, deadline);
        }
        if (on_table) on_table();
      },
      [&] { return !deadline.expired(); });
}

bool DistanceTables::complete_all(int threads, const Deadline& deadline) {
  for_each_index_on_threads(
      instance_->num_agents(), threads,
      [&](int i) {
        if (!tables_[i]) tables_[i] = make(i);
        tables_[i]->complete_within(deadline);
      },
      [&] { return !deadline.expired(); });
  for (int i = 0; i < instance_->num_agents(); ++i) {
    if (!tables_[i] || !tables_[i]->is_complete()) return false;
  }
  return true;
}

std::vector<int> start_distances_low_memory(const Instance& instance, int threads) {
  std::vector<int> distances(instance.num_agents(), 0);
  for_each_index_on_threads(
      instance.num_agents(), threads,
      [&](int i) {
        DistanceTable table(*instance.model, instance.goals[i], 0, instance.starts[i].cell);
        distances[i] = table.get(instance.starts[i]);
      },
      [] { return true; });
  return distances;
}

long long DistanceTables::expansions() const {
  long long total = 0;
  for (const auto& t : tables_) total += t ? t->expansions() : 0;
  return total;
}

std::size_t DistanceTables::bytes() const {
  std::size_t total = 0;
  for (const auto& t : tables_) total += t ? t->bytes() : 0;
  return total;
}

}  // namespace mawpf
