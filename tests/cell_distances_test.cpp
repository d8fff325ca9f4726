#include "mawpf/search/cell_distances.hpp"

#include <gtest/gtest.h>

#include <deque>
#include <string>
#include <vector>

#include "test_util.hpp"

namespace mawpf {
namespace {

// The oracle: a plain breadth-first search with one int per cell.
std::vector<int> plain_bfs(const MotionModel& model, int goal) {
  const Grid& grid = model.grid();
  std::vector<int> dist(static_cast<std::size_t>(grid.width()) * grid.height(), -1);
  std::deque<int> queue{goal};
  dist[goal] = 0;
  while (!queue.empty()) {
    const int c = queue.front();
    queue.pop_front();
    for (int d = 0; d < 4; ++d) {
      if (model.free_run(c, d) < 1) continue;
      const int n = c + model.delta(d);
      if (dist[n] >= 0) continue;
      dist[n] = dist[c] + 1;
      queue.push_back(n);
    }
  }
  return dist;
}

void expect_matches_bfs(const MotionModel& model, int goal, const CellDistances& cells) {
  const std::vector<int> oracle = plain_bfs(model, goal);
  const Grid& grid = model.grid();
  for (int c = 0; c < grid.width() * grid.height(); ++c) {
    if (!grid.passable(c)) continue;
    const int expected = oracle[c] < 0 ? CellDistances::kUnreachable : oracle[c];
    ASSERT_EQ(cells[model.passable_index(c)], expected) << "cell " << c;
  }
}

TEST(CellDistances, MatchThePlainSearchOnBenchmarkMaps) {
  for (const char* name : {"random-64-64-20", "warehouse-10-20-10-2-1", "room-32-32-4"}) {
    auto grid = testing::shared_map(name);
    MotionModel model(*grid, ModelParams{});
    CellDistances cells;
    for (int goal = 0, tried = 0; goal < grid->width() * grid->height() && tried < 5; goal += 397) {
      if (!grid->passable(goal)) continue;
      ++tried;
      cells.compute(model, goal);
      expect_matches_bfs(model, goal, cells);
      // About one byte per cell: the point of the encoding.
      EXPECT_LE(cells.bytes(), cells.size() + cells.size() / 8 + 64 * sizeof(std::uint32_t)) << name;
    }
  }
}

// A wall with one gap at the far end puts cells 600 moves from the goal next
// (by passable index) to cells 288 moves away: their offsets do not fit in a
// byte and come from the exception list. The pocket behind the last wall is
// another component.
TEST(CellDistances, FarApartNeighboursAndUnreachableCells) {
  const std::string open(300, '.');
  std::string wall(300, '@');
  wall.back() = '.';
  std::string pocket(300, '@');
  pocket[0] = '.';
  auto grid = testing::inline_map(open + "\n" + wall + "\n" + open + "\n" + std::string(300, '@') + "\n" + pocket);
  MotionModel model(*grid, ModelParams{});
  CellDistances cells;
  cells.compute(model, grid->cell(0, 0));
  EXPECT_GT(cells.exceptions(), 0u);
  expect_matches_bfs(model, grid->cell(0, 0), cells);
  EXPECT_EQ(cells[model.passable_index(grid->cell(0, 2))], 600);
  EXPECT_EQ(cells[model.passable_index(grid->cell(0, 4))], CellDistances::kUnreachable);
}

}  // namespace
}  // namespace mawpf
