#include "mawpf/search/kinematic_bound.hpp"

#include <algorithm>

namespace mawpf {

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

int KinematicBound::turns(int heading, int need, int goal_heading) const {
  return turns_[(static_cast<std::size_t>(heading) * 16 + need) * model_->num_headings() + goal_heading];
}

int KinematicBound::operator()(const AgentState& s, int cell_distance, const AgentState& goal) const {
  if (cell_distance == 0) {
    // With no direction to visit, the walk is the shorter way round the circle.
    if (s.speed == 0) return turns(s.heading, 0, goal.heading);
    return 2;  // it must leave the cell and come back
  }
  const Grid& grid = model_->grid();
  const int dx = grid.x(goal.cell) - grid.x(s.cell), dy = grid.y(goal.cell) - grid.y(s.cell);
  // Directions 0 east, 1 north (up the page, -y), 2 west, 3 south.
  const int need = (dx > 0 ? 1 : 0) | (dy < 0 ? 2 : 0) | (dx < 0 ? 4 : 0) | (dy > 0 ? 8 : 0);
  const int turns = this->turns(s.heading, need, goal.heading);
  // From rest the first rotation's last step may also accelerate.
  return min_steps(cell_distance, s.speed) + (s.speed == 0 ? std::max(turns - 1, 0) : turns);
}

}  // namespace mawpf
