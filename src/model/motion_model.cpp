#include "mawpf/model/motion_model.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>

namespace mawpf {

MotionModel::MotionModel(const Grid& grid, ModelParams params)
    : grid_(&grid),
      params_(params),
      states_per_cell_(4 * (params.vmax + 1) + 4 * (params.trot - 1)),
      delta_{1, -grid.width(), -1, grid.width()} {
  if ((states_per_cell_ & (states_per_cell_ - 1)) == 0) per_cell_shift_ = std::countr_zero(static_cast<unsigned>(states_per_cell_));
  passable_index_.assign(grid.num_cells(), -1);
  for (int c = 0; c < grid.num_cells(); ++c) {
    if (!grid.passable(c)) continue;
    passable_index_[c] = num_passable_++;
    passable_cells_.push_back(c);
  }
  run_.assign(static_cast<std::size_t>(grid.num_cells()) * 4, 0);
  const int dx[4] = {1, 0, -1, 0}, dy[4] = {0, -1, 0, 1};
  for (int c = 0; c < grid.num_cells(); ++c) {
    if (!grid.passable(c)) continue;
    for (int d = 0; d < 4; ++d) {
      int n = 0;
      while (n < params.vmax && grid.passable(grid.x(c) + dx[d] * (n + 1), grid.y(c) + dy[d] * (n + 1))) ++n;
      run_[c * 4 + d] = static_cast<std::uint8_t>(n);
    }
  }
  neighbours_.assign(static_cast<std::size_t>(num_passable_) * 4, kNoNeighbour);
  for (int p = 0; p < num_passable_; ++p) {
    const int c = passable_cells_[p];
    for (int d = 0; d < 4; ++d) {
      if (run_[c * 4 + d] > 0) neighbours_[p * 4 + d] = static_cast<std::uint32_t>(passable_index_[c + delta_[d]]);
    }
  }
  // states_per_cell_ <= 4 * 17 + 4 * 15 (Vmax, Trot <= 16): local slots fit a byte.
  if (states_per_cell_ > 256) throw std::invalid_argument("MotionModel: Vmax or Trot out of range");
  for (int h = 0; h < num_headings(); ++h) {
    for (int v = 0; v <= params_.vmax; ++v) local_of_.push_back(static_cast<std::uint8_t>(local_formula(h, v)));
  }
  for (int local = 0; local < states_per_cell_; ++local) {
    const AgentState s = local_state(local);
    const int direction = params_.is_cardinal(s.heading) ? params_.direction(s.heading) : -1;
    local_slots_.push_back(LocalSlot{s.heading, s.speed, static_cast<std::int8_t>(direction)});
  }
  build_primitives();
}

void MotionModel::build_primitives() {
  const int headings = num_headings(), vmax = params_.vmax;
  forward_.assign(static_cast<std::size_t>(headings) * (vmax + 1), {});
  reverse_.assign(forward_.size(), {});
  for (int h = 0; h < headings; ++h) {
    for (int v = 0; v <= vmax; ++v) {
      if (v > 0 && !is_cardinal(h)) continue;  // unreachable slot
      // Movements: (heading after, cells moved). Forward with v = 0 equals stay.
      std::vector<std::pair<int, int>> moves;
      if (v == 0) {
        moves.push_back({h, 0});
        moves.push_back({(h + 1) % headings, 0});
        moves.push_back({(h + headings - 1) % headings, 0});
      } else {
        moves.push_back({h, v});
      }
      auto& out = forward_[slot(h, v)];
      for (const auto& [nh, moved] : moves) {
        const bool cardinal = is_cardinal(nh);
        std::vector<int> speeds = {v};                    // keep
        if (v < vmax && cardinal) speeds.push_back(v + 1);  // accelerate
        if (v > 0 && cardinal) speeds.push_back(v - 1);     // decelerate
        for (int nv : speeds) {
          if (nv > 0 && !cardinal) continue;
          const Primitive p{static_cast<std::uint8_t>(nh), static_cast<std::uint8_t>(nv),
                            static_cast<std::uint8_t>(moved), static_cast<std::uint8_t>(local_index(nh, nv)),
                            static_cast<std::uint8_t>(params_.direction(h))};
          const bool duplicate = std::any_of(out.begin(), out.end(), [&](const Primitive& q) {
            return q.heading == p.heading && q.speed == p.speed && q.move == p.move;
          });
          if (!duplicate) out.push_back(p);
        }
      }
      for (const Primitive& p : out) {
        reverse_[slot(p.heading, p.speed)].push_back(
            Primitive{static_cast<std::uint8_t>(h), static_cast<std::uint8_t>(v), p.move,
                      static_cast<std::uint8_t>(local_index(h, v)), p.direction});
      }
    }
  }
  reverse_by_local_.assign(states_per_cell_, {});
  for (int h = 0; h < headings; ++h) {
    for (int v = 0; v <= vmax; ++v) {
      if (v > 0 && !is_cardinal(h)) continue;
      reverse_by_local_[local_index(h, v)] = reverse_[slot(h, v)];
    }
  }
}

AgentState MotionModel::state_at(std::uint32_t index) const {
  const std::uint32_t passable = index / static_cast<std::uint32_t>(states_per_cell_);
  const LocalSlot& slot = local_slots_[index - passable * static_cast<std::uint32_t>(states_per_cell_)];
  return AgentState{passable_cells_[passable], slot.heading, slot.speed};
}

AgentState MotionModel::local_state(int local) const {
  const int cardinal_slots = 4 * (params_.vmax + 1);
  if (local < cardinal_slots) {
    return AgentState{0, static_cast<std::uint8_t>((local / (params_.vmax + 1)) * params_.trot),
                      static_cast<std::uint8_t>(local % (params_.vmax + 1))};
  }
  const int k = local - cardinal_slots;  // k = d*(Trot-1) + (r-1)
  const int d = k / (params_.trot - 1), r = k % (params_.trot - 1) + 1;
  return AgentState{0, static_cast<std::uint8_t>(d * params_.trot + r), 0};
}

bool MotionModel::is_valid_state(const AgentState& s) const {
  return grid_->passable(s.cell) && s.heading < num_headings() && s.speed <= params_.vmax &&
         (s.speed == 0 || is_cardinal(s.heading));
}

std::vector<AgentState> MotionModel::successors(const AgentState& s) const {
  std::vector<AgentState> out;
  for_each_successor(s, [&](const AgentState& n) { out.push_back(n); });
  return out;
}

std::vector<int> MotionModel::swept_cells(int from, int to) const {
  std::vector<int> cells;
  for_each_swept_cell(from, to, [&](int c) { cells.push_back(c); });
  return cells;
}

AgentState MotionModel::next_on_stop_path(const AgentState& s) const {
  if (s.speed == 0) return s;
  const int dir = params_.direction(s.heading);
  return AgentState{s.cell + s.speed * delta_[dir], s.heading, static_cast<std::uint8_t>(s.speed - 1)};
}

std::vector<AgentState> MotionModel::stop_path(const AgentState& s) const {
  std::vector<AgentState> path;
  for (AgentState cur = s; cur.speed > 0;) {
    cur = next_on_stop_path(cur);
    path.push_back(cur);
  }
  return path;
}

bool MotionModel::stop_path_is_free(const AgentState& s) const {
  if (!grid_->passable(s.cell)) return false;
  for (AgentState cur = s; cur.speed > 0; cur = next_on_stop_path(cur)) {
    if (free_run(cur.cell, params_.direction(cur.heading)) < cur.speed) return false;
  }
  return true;
}

}  // namespace mawpf
