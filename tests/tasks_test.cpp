// Lifelong task files (SPEC 8): reading with file:line errors, generation.
#include "mawpf/io/tasks.hpp"

#include <gtest/gtest.h>

#include "mawpf/util/error.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

const char* kRows = "....\n.@@.\n....";

std::string error_of(const std::string& text) {
  const auto grid = testing::inline_map(kRows);
  try {
    parse_tasks(text, "t.tasks", *grid);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Tasks, ParsesCellsInFileOrderSkippingBlankAndCommentLines) {
  const auto grid = testing::inline_map(kRows);
  const TaskList t = parse_tasks("tasks 1\n0 0\n\n# a comment\n3 2\r\n  1 0  \n", "t.tasks", *grid);
  EXPECT_EQ(t.cells, (std::vector<int>{grid->cell(0, 0), grid->cell(3, 2), grid->cell(1, 0)}));
  EXPECT_EQ(t.lines, (std::vector<int>{2, 5, 6}));
  EXPECT_TRUE(parse_tasks("tasks 1", "t.tasks", *grid).cells.empty());
}

TEST(Tasks, BadLinesNameFileAndLine) {
  EXPECT_EQ(error_of("tasks 2\n0 0\n"), "t.tasks:1: expected the header line 'tasks 1'");
  EXPECT_EQ(error_of(""), "t.tasks:1: expected the header line 'tasks 1'");
  EXPECT_EQ(error_of("tasks 1\n0 0\n1 1\n"), "t.tasks:3: task (1,1) is on a blocked cell");
  EXPECT_EQ(error_of("tasks 1\n\n4 0\n"), "t.tasks:3: task (4,0) is outside the map");
  EXPECT_EQ(error_of("tasks 1\n0 -1\n"), "t.tasks:2: task (0,-1) is outside the map");
  EXPECT_EQ(error_of("tasks 1\n0 0 1\n"), "t.tasks:2: expected 'x y', found 3 fields");
  EXPECT_EQ(error_of("tasks 1\n0 a\n"), "t.tasks:2: x and y must be integers: '0 a'");
  EXPECT_EQ(error_of("tasks 1\n1.5 0\n"), "t.tasks:2: x and y must be integers: '1.5 0'");
}

TEST(Tasks, GeneratedTasksAreInTheLargestComponentWithoutRepeats) {
  // Left block: 2 cells; right block: 6 cells (the largest component).
  const auto grid = testing::inline_map(".@...\n.@...");
  const std::vector<int> tasks = generate_tasks(*grid, 500, 7);
  ASSERT_EQ(tasks.size(), 500u);
  const auto& comp = grid->components();
  std::vector<int> hits(grid->num_cells(), 0);
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    EXPECT_EQ(comp[tasks[k]], comp[grid->cell(2, 0)]);
    if (k > 0) {
      EXPECT_NE(tasks[k], tasks[k - 1]) << k;
    }
    ++hits[tasks[k]];
  }
  for (int x = 2; x < 5; ++x) {
    for (int y = 0; y < 2; ++y) EXPECT_GT(hits[grid->cell(x, y)], 50) << x << "," << y;  // ~83 each
  }
  EXPECT_EQ(generate_tasks(*grid, 500, 7), tasks);
  EXPECT_NE(generate_tasks(*grid, 500, 8), tasks);
}

TEST(Tasks, FormatRoundTrips) {
  const auto grid = testing::shared_map("warehouse-20-40-10-2-2");
  const std::vector<int> tasks = generate_tasks(*grid, 200, 1);
  EXPECT_EQ(parse_tasks(format_tasks(*grid, tasks), "x", *grid).cells, tasks);
}

}  // namespace
}  // namespace mawpf
