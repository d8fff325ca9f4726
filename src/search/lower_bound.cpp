#include "mawpf/search/lower_bound.hpp"

#include <algorithm>
#include <cstdlib>
#include <optional>

#include "mawpf/search/distance_table.hpp"
#include "search/index_threads.hpp"

namespace mawpf {

int cheap_distance_bound(const MotionModel& model, const AgentState& start, const AgentState& goal) {
  const Grid& grid = model.grid();
  const int manhattan = std::abs(grid.x(start.cell) - grid.x(goal.cell)) +
                        std::abs(grid.y(start.cell) - grid.y(goal.cell));
  const int headings = model.num_headings();
  const int turn = std::abs(static_cast<int>(start.heading) - static_cast<int>(goal.heading)) % headings;
  const int rotations = std::min(turn, headings - turn);
  const int moving_steps = (manhattan + model.vmax() - 1) / model.vmax();
  // Starts and goals are at rest (v = 0): moving needs one accelerating step first,
  // which is not a moving step (it may be a rotation step).
  const int resting_steps = std::max(rotations, manhattan > 0 ? 1 : 0);
  return moving_steps + resting_steps;
}

LowerBound lower_bound_within(const Instance& instance, const Deadline& deadline, int threads) {
  const int n = instance.num_agents();
  std::vector<std::optional<std::uint16_t>> exact(n);
  for_each_index_on_threads(
      n, threads,
      [&](int i) {
        DistanceTable table(*instance.model, instance.goals[i]);
        exact[i] = table.get_within(instance.starts[i], deadline);
      },
      [&] { return !deadline.expired(); });
  LowerBound bound;
  for (int i = 0; i < n; ++i) {
    if (exact[i]) {
      if (*exact[i] == DistanceTable::kUnreachable) bound.unreachable = true;
      bound.value += *exact[i];
      ++bound.exact_agents;
    } else {
      bound.value += cheap_distance_bound(*instance.model, instance.starts[i], instance.goals[i]);
      bound.exact = false;
    }
  }
  return bound;
}

}  // namespace mawpf
