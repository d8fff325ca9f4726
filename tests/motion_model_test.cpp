#include "mawpf/model/motion_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "test_util.hpp"

namespace mawpf {
namespace {

using testing::at;
using testing::inline_map;

ModelParams model(int vmax, int trot) {
  ModelParams p;
  p.vmax = vmax;
  p.trot = trot;
  return p;
}

TEST(MotionModel, StateIndexRoundTripsForEveryState) {
  auto grid = inline_map("..@\n...");
  for (auto [vmax, trot] : {std::pair{2, 2}, {1, 1}, {3, 4}}) {
    MotionModel m(*grid, model(vmax, trot));
    EXPECT_EQ(m.states_per_cell(), 4 * (vmax + 1) + 4 * (trot - 1));
    EXPECT_EQ(m.num_states(), static_cast<std::size_t>(grid->num_passable()) * m.states_per_cell());
    std::set<std::uint32_t> seen;
    for (std::uint32_t i = 0; i < m.num_states(); ++i) {
      const AgentState s = m.state_at(i);
      ASSERT_TRUE(m.is_valid_state(s));
      ASSERT_EQ(m.index(s), i);
      seen.insert(i);
    }
    EXPECT_EQ(seen.size(), m.num_states());
  }
}

TEST(MotionModel, SuccessorsAtRestOnCardinalHeading) {
  auto grid = inline_map(".....");
  MotionModel m(*grid, model(2, 2));
  const auto succ = m.successors(at(*grid, 2, 0, 0, 0));
  // stay, stay+accelerate, rotate +1 and rotate -1 (non-cardinal: no speed change)
  const std::set<AgentState> expected = {at(*grid, 2, 0, 0, 0), at(*grid, 2, 0, 0, 1), at(*grid, 2, 0, 1, 0),
                                         at(*grid, 2, 0, 7, 0)};
  EXPECT_EQ(std::set<AgentState>(succ.begin(), succ.end()), expected);
}

TEST(MotionModel, RotationLandingOnCardinalMayAccelerate) {
  auto grid = inline_map(".....");
  MotionModel m(*grid, model(2, 2));
  const auto succ = m.successors(at(*grid, 2, 0, 1, 0));  // 45 degrees
  const std::set<AgentState> expected = {at(*grid, 2, 0, 1, 0), at(*grid, 2, 0, 0, 0), at(*grid, 2, 0, 0, 1),
                                         at(*grid, 2, 0, 2, 0), at(*grid, 2, 0, 2, 1)};
  EXPECT_EQ(std::set<AgentState>(succ.begin(), succ.end()), expected);
}

TEST(MotionModel, MovingForwardKeepsAcceleratesOrDecelerates) {
  auto grid = inline_map(".......");
  MotionModel m(*grid, model(2, 2));
  const auto succ = m.successors(at(*grid, 1, 0, 0, 1));
  const std::set<AgentState> expected = {at(*grid, 2, 0, 0, 0), at(*grid, 2, 0, 0, 1), at(*grid, 2, 0, 0, 2)};
  EXPECT_EQ(std::set<AgentState>(succ.begin(), succ.end()), expected);
  // Speed 2 at the map edge minus one: the swept segment would leave the map.
  EXPECT_TRUE(m.successors(at(*grid, 5, 0, 0, 2)).empty());
}

TEST(MotionModel, ObstacleInsideTheSweptSegmentBlocksTheMove) {
  auto grid = inline_map("..@..");
  MotionModel m(*grid, model(2, 2));
  EXPECT_TRUE(m.successors(at(*grid, 0, 0, 0, 2)).empty());
  EXPECT_FALSE(m.stop_path_is_free(at(*grid, 0, 0, 0, 2)));
  EXPECT_FALSE(m.stop_path_is_free(at(*grid, 1, 0, 0, 1)));
  EXPECT_TRUE(m.stop_path_is_free(at(*grid, 0, 0, 0, 1)));
}

TEST(MotionModel, NorthIsUpThePage) {
  auto grid = inline_map(".\n.\n.");
  MotionModel m(*grid, model(1, 1));
  // heading 1 (90 degrees) at speed 1 from the bottom row moves to row 1.
  const auto succ = m.successors(at(*grid, 0, 2, 1, 1));
  ASSERT_FALSE(succ.empty());
  for (const auto& s : succ) EXPECT_EQ(grid->y(s.cell), 1);
}

TEST(MotionModel, StopPathDeceleratesOneUnitPerStep) {
  auto grid = inline_map("........");
  MotionModel m(*grid, model(3, 1));
  const auto path = m.stop_path(at(*grid, 0, 0, 0, 3));
  ASSERT_EQ(path.size(), 3u);
  EXPECT_EQ(path[0], at(*grid, 3, 0, 0, 2));
  EXPECT_EQ(path[1], at(*grid, 5, 0, 0, 1));
  EXPECT_EQ(path[2], at(*grid, 6, 0, 0, 0));  // v(v+1)/2 = 6 cells ahead
  EXPECT_TRUE(m.stop_path(at(*grid, 0, 0, 0, 0)).empty());
}

TEST(MotionModel, PredecessorsAreExactlyTheReversedSuccessors) {
  auto grid = inline_map("....@\n.@...\n.....");
  for (auto [vmax, trot] : {std::pair{2, 2}, {3, 1}, {1, 3}}) {
    MotionModel m(*grid, model(vmax, trot));
    std::multiset<std::pair<std::uint32_t, std::uint32_t>> forward, backward;
    for (std::uint32_t i = 0; i < m.num_states(); ++i) {
      const AgentState s = m.state_at(i);
      m.for_each_successor(s, [&](const AgentState& n) { forward.insert({i, m.index(n)}); });
      m.for_each_predecessor(s, [&](const AgentState& p) { backward.insert({m.index(p), i}); });
    }
    EXPECT_EQ(forward, backward) << "vmax=" << vmax << " trot=" << trot;
    EXPECT_GT(forward.size(), m.num_states());
  }
}

TEST(MotionModel, SweptCellsCoverTheWholeSegment) {
  auto grid = inline_map(".....\n.....\n.....");
  MotionModel m(*grid, model(2, 2));
  EXPECT_EQ(m.swept_cells(grid->cell(0, 1), grid->cell(2, 1)),
            (std::vector<int>{grid->cell(0, 1), grid->cell(1, 1), grid->cell(2, 1)}));
  EXPECT_EQ(m.swept_cells(grid->cell(4, 2), grid->cell(4, 0)),
            (std::vector<int>{grid->cell(4, 2), grid->cell(4, 1), grid->cell(4, 0)}));
  EXPECT_EQ(m.swept_cells(grid->cell(3, 0), grid->cell(3, 0)), (std::vector<int>{grid->cell(3, 0)}));
}

}  // namespace
}  // namespace mawpf
