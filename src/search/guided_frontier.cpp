#include "mawpf/search/guided_frontier.hpp"

#include <cstdlib>

namespace mawpf {

bool GuidedFrontier::start(const MotionModel& model, int focus_cell) {
  const Grid& grid = model.grid();
  const int vmax = model.vmax();
  if (grid.width() + grid.height() >= 0xFFFF) return false;
  const int per_cell = model.states_per_cell();
  const std::size_t passable = model.num_states() / static_cast<std::size_t>(per_cell);
  const int fx = grid.x(focus_cell), fy = grid.y(focus_cell);
  h_.resize(passable);
  for (std::size_t p = 0; p < passable; ++p) {
    const int cell = model.cell_of_index(static_cast<std::uint32_t>(p * per_cell));
    const int cells = std::abs(grid.x(cell) - fx) + std::abs(grid.y(cell) - fy);
    h_[p] = static_cast<std::uint16_t>((cells + vmax - 1) / vmax);
  }
  closed_.assign((model.num_states() + 63) / 64, 0);
  for (auto& b : buckets_) b.clear();
  current_ = 0;
  head_ = 0;
  f_ = 0;
  return true;
}

bool GuidedFrontier::next_bucket() {
  for (int k = 0; k < 3; ++k) {
    buckets_[current_].clear();
    head_ = 0;
    ++f_;
    current_ = (current_ + 1) % 3;
    if (!buckets_[current_].empty()) return true;
  }
  return false;
}

void GuidedFrontier::release() {
  for (auto& b : buckets_) std::vector<std::uint32_t>().swap(b);
  std::vector<std::uint16_t>().swap(h_);
  std::vector<std::uint64_t>().swap(closed_);
  current_ = 0;
  head_ = 0;
}

std::size_t GuidedFrontier::bytes() const {
  std::size_t total = h_.capacity() * sizeof(std::uint16_t) + closed_.capacity() * sizeof(std::uint64_t);
  for (const auto& b : buckets_) total += b.capacity() * sizeof(std::uint32_t);
  return total;
}

}  // namespace mawpf
