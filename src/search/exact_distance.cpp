#include "mawpf/search/exact_distance.hpp"

#include <algorithm>
#include <atomic>

#include "search/index_threads.hpp"

namespace mawpf {

ExactDistanceSearch::ExactDistanceSearch(const MotionModel& model)
    : model_(&model), bound_(model), g_plus_one_(model.num_states(), 0) {}

void ExactDistanceSearch::clear() {
  for (std::uint32_t s : touched_) g_plus_one_[s] = 0;
  touched_.clear();
  for (auto& bucket : buckets_) bucket.clear();
}

std::optional<int> ExactDistanceSearch::run(const CellDistances& cell_distance,
                                            const AgentState& start, const AgentState& goal,
                                            const Deadline& deadline) {
  const MotionModel& model = *model_;
  auto h_of = [&](const AgentState& s) {
    const std::uint16_t d = cell_distance[model.passable_index(s.cell)];
    return d == CellDistances::kUnreachable ? -1 : bound_(s, d, goal);
  };
  clear();
  const int f0 = h_of(start);
  if (f0 < 0) return -1;
  const std::uint32_t target = model.index(goal);
  // Buckets by f - f0 (unit costs, integer bounds); each bucket is a stack,
  // so among equal f the deepest state comes first. f is never below the
  // parent's (pathmax), so no entry lands in a bucket already passed even
  // where the bound is inconsistent. A state reached again with a smaller g
  // is pushed again; the stale entry is skipped when popped.
  auto& buckets = buckets_;
  auto push = [&](std::uint32_t s, int g, int f) {
    if (g_plus_one_[s] == 0) touched_.push_back(s);
    g_plus_one_[s] = static_cast<std::uint16_t>(g + 1);
    const auto b = static_cast<std::size_t>(f - f0);
    if (b >= buckets.size()) buckets.resize(b + 1);
    buckets[b].push_back(Entry{s, static_cast<std::uint16_t>(g)});
  };
  push(model.index(start), 0, f0);
  long long expanded = 0;
  for (std::size_t b = 0; b < buckets.size(); ++b) {
    while (!buckets[b].empty()) {
      const Entry e = buckets[b].back();
      buckets[b].pop_back();
      const int g = e.g;
      if (g_plus_one_[e.state] - 1 < g) continue;  // stale: reached cheaper since
      if (e.state == target) {
        expansions_ += expanded;
        return g;
      }
      if (++expanded % 4096 == 0 && deadline.expired()) {
        proven_bound_ = static_cast<int>(b) + f0;
        expansions_ += expanded;
        return std::nullopt;
      }
      if (g + 1 >= 0xFFFE) continue;
      const int f = static_cast<int>(b) + f0;
      model.for_each_successor(model.state_at(e.state), [&](const AgentState& next) {
        if (next.speed > 0 && !model.stop_path_is_free(next)) return;
        const std::uint32_t key = model.index(next);
        if (g_plus_one_[key] != 0 && g_plus_one_[key] <= g + 2) return;
        const int h = h_of(next);
        if (h >= 0) push(key, g + 1, std::max(g + 1 + h, f));
      });
    }
  }
  expansions_ += expanded;
  return -1;
}

StartDistances exact_start_distances(const Instance& instance, DistanceTables& tables, int threads,
                                     const Deadline& budget, const std::function<void()>& on_settled) {
  const int n = instance.num_agents();
  StartDistances out{std::vector<int>(n, 0), n};
  std::vector<int> searched;  // agents whose capped table does not reach the start
  for (int i = 0; i < n; ++i) {
    DistanceTable& table = tables.agent(i);
    const AgentState& start = instance.starts[i];
    // After get() a capped table has searched to its radius: the start is
    // labelled (exact) or the value is an estimate.
    const int d = table.get(start);
    if (!table.is_capped() || table.labelled(start)) {
      out.distances[i] = d;
      if (on_settled) on_settled();
    } else {
      searched.push_back(i);
    }
  }
  // Until its search ends, an agent counts with the bound that guides it; a
  // start in another component of the cell graph needs no search.
  const KinematicBound bound(*instance.model);
  std::erase_if(searched, [&](int i) {
    const int cells = tables.agent(i).cell_distances()[instance.model->passable_index(instance.starts[i].cell)];
    if (cells == CellDistances::kUnreachable) {
      out.distances[i] = DistanceTable::kUnreachable;
      if (on_settled) on_settled();
      return true;
    }
    out.distances[i] = bound(instance.starts[i], cells, instance.goals[i]);
    return false;
  });
  if (searched.empty()) return out;
  std::atomic<int> inexact{static_cast<int>(searched.size())};
  // One search (and its state-sized scratch) per thread, reused agent after agent.
  for_each_index_with_state(
      static_cast<int>(searched.size()), threads, [&] { return ExactDistanceSearch(*instance.model); },
      [&](ExactDistanceSearch& search, int k) {
        const int i = searched[k];
        const auto d = search.run(tables.agent(i).cell_distances(), instance.starts[i], instance.goals[i], budget);
        if (d) {
          out.distances[i] = *d < 0 ? DistanceTable::kUnreachable : *d;
          --inexact;
          if (on_settled) on_settled();
        } else {
          out.distances[i] = std::max(out.distances[i], search.proven_bound());
        }
      },
      [&] { return !budget.expired(); });
  out.exact_agents = n - inexact;
  return out;
}

}  // namespace mawpf
