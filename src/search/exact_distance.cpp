#include "mawpf/search/exact_distance.hpp"

#include <algorithm>
#include <atomic>

#include "search/flat_hash_map.hpp"
#include "search/index_threads.hpp"

namespace mawpf {

namespace {
constexpr std::uint16_t kFar = 0xFFFF;
}  // namespace

KinematicBound::KinematicBound(const MotionModel& model) : model_(&model) {
  const int vmax = model.vmax();
  // Past Vmax * (Vmax + 1) cells the optimal profile cruises at Vmax for
  // longer: each further Vmax cells cost exactly one step more.
  cruise_from_ = 4 * vmax * (vmax + 1) + 4;
  const int speeds = vmax + 1;
  steps_.assign(static_cast<std::size_t>(cruise_from_ + 1) * speeds, 0);
  for (int v = 0; v <= vmax; ++v) steps_[v] = v;  // nothing left to cover: brake
  for (int d = 1; d <= cruise_from_; ++d) {
    // Speeds >= 1 move first (to a smaller d), so they are known before v = 0.
    for (int v = 1; v <= vmax; ++v) {
      const int rest = std::max(d - v, 0);
      int best = 1 << 29;
      for (int w = std::max(v - 1, 0); w <= std::min(v + 1, vmax); ++w) {
        best = std::min(best, steps_[rest * speeds + w]);
      }
      steps_[d * speeds + v] = 1 + best;
    }
    steps_[d * speeds] = 1 + steps_[d * speeds + 1];
  }
  build_turn_table();
}

void KinematicBound::build_turn_table() {
  const int n = model_->num_headings(), trot = model_->trot();
  const auto mask_of = [&](int h) { return h % trot == 0 ? 1 << (h / trot) : 0; };
  turns_.assign(static_cast<std::size_t>(n) * 16 * n, 0xFF);
  std::vector<int> dist(static_cast<std::size_t>(n) * 16);
  std::vector<int> queue;
  for (int h0 = 0; h0 < n; ++h0) {
    // BFS over (heading, directions visited so far), one unit per step.
    std::fill(dist.begin(), dist.end(), -1);
    queue.assign(1, h0 * 16 + mask_of(h0));
    dist[queue[0]] = 0;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int h = queue[q] / 16, mask = queue[q] % 16;
      for (const int step : {1, n - 1}) {
        const int next = (h + step) % n;
        const int key = next * 16 + (mask | mask_of(next));
        if (dist[key] >= 0) continue;
        dist[key] = dist[queue[q]] + 1;
        queue.push_back(key);
      }
    }
    for (int need = 0; need < 16; ++need) {
      for (int visited = 0; visited < 16; ++visited) {
        if ((visited & need) != need) continue;
        for (int g = 0; g < n; ++g) {
          const int d = dist[g * 16 + visited];
          std::uint8_t& slot = turns_[(static_cast<std::size_t>(h0) * 16 + need) * n + g];
          if (d >= 0 && d < slot) slot = static_cast<std::uint8_t>(d);
        }
      }
    }
  }
}

int KinematicBound::min_steps(int d, int v) const {
  const int speeds = model_->vmax() + 1;
  if (d <= cruise_from_) return steps_[d * speeds + v];
  const int extra = (d - cruise_from_ + model_->vmax() - 1) / model_->vmax();
  return steps_[(d - extra * model_->vmax()) * speeds + v] + extra;
}

int KinematicBound::rotations_between(int a, int b) const {
  const int n = model_->num_headings();
  const int turn = ((a - b) % n + n) % n;
  return std::min(turn, n - turn);
}

int KinematicBound::operator()(const AgentState& s, int cell_distance, const AgentState& goal) const {
  if (cell_distance == 0) {
    if (s.speed == 0) return rotations_between(s.heading, goal.heading);
    return 2;  // it must leave the cell and come back
  }
  const Grid& grid = model_->grid();
  const int dx = grid.x(goal.cell) - grid.x(s.cell), dy = grid.y(goal.cell) - grid.y(s.cell);
  // Directions 0 east, 1 north (up the page, -y), 2 west, 3 south.
  const int need = (dx > 0 ? 1 : 0) | (dy < 0 ? 2 : 0) | (dx < 0 ? 4 : 0) | (dy > 0 ? 8 : 0);
  const int n = model_->num_headings();
  const int turns = turns_[(static_cast<std::size_t>(s.heading) * 16 + need) * n + goal.heading];
  // From rest the first rotation's last step may also accelerate.
  return min_steps(cell_distance, s.speed) + (s.speed == 0 ? std::max(turns - 1, 0) : turns);
}

ExactDistanceSearch::ExactDistanceSearch(const MotionModel& model)
    : model_(&model), bound_(model), g_plus_one_(model.num_states(), 0) {}

void ExactDistanceSearch::clear() {
  for (std::uint32_t s : touched_) g_plus_one_[s] = 0;
  touched_.clear();
  for (auto& bucket : buckets_) bucket.clear();
}

std::optional<int> ExactDistanceSearch::run(std::span<const std::uint16_t> cell_distance,
                                            const AgentState& start, const AgentState& goal,
                                            const Deadline& deadline) {
  const MotionModel& model = *model_;
  auto h_of = [&](const AgentState& s) {
    const std::uint16_t d = cell_distance[model.passable_index(s.cell)];
    return d == kFar ? -1 : bound_(s, d, goal);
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
      if (++expanded % 4096 == 0 && deadline.expired()) return std::nullopt;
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

std::optional<std::vector<int>> exact_start_distances(const Instance& instance, DistanceTables& tables,
                                                      int threads, const Deadline& deadline) {
  const int n = instance.num_agents();
  std::vector<int> distances(n, 0);
  std::vector<int> searched;  // agents whose capped table does not reach the start
  for (int i = 0; i < n; ++i) {
    DistanceTable& table = tables.agent(i);
    const AgentState& start = instance.starts[i];
    // After get() a capped table has searched to its radius: the start is
    // labelled (exact) or the value is an estimate.
    const int d = table.get(start);
    if (!table.is_capped() || table.labelled(start)) {
      distances[i] = d;
    } else {
      searched.push_back(i);
    }
  }
  if (searched.empty()) return distances;
  std::atomic<bool> timed_out{false};
  std::atomic<int> next{0};
  const int n_searched = static_cast<int>(searched.size());
  // One search (and its state-sized scratch) per thread, reused agent after agent.
  for_each_index_on_threads(
      std::min(std::max(threads, 1), n_searched), threads,
      [&](int) {
        ExactDistanceSearch search(*instance.model);
        for (int k = next++; k < n_searched && !timed_out && !deadline.expired(); k = next++) {
          const int i = searched[k];
          const auto d = search.run(tables.agent(i).cell_distances(), instance.starts[i], instance.goals[i],
                                    deadline);
          if (!d) timed_out = true;
          distances[i] = !d || *d < 0 ? DistanceTable::kUnreachable : *d;
        }
      },
      [&] { return !timed_out && !deadline.expired(); });
  if (timed_out || deadline.expired()) return std::nullopt;
  return distances;
}

}  // namespace mawpf
