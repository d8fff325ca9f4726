#include "mawpf/search/reservation_table.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "mawpf/model/grid.hpp"

namespace mawpf {
namespace {

constexpr std::uint8_t kEast = 0, kWest = 4;  // heading indices at Trot = 2

// A one-row corridor of `width` free cells; cell id = x.
Grid corridor(int width) {
  return parse_map("type octile\nheight 1\nwidth " + std::to_string(width) + "\nmap\n" +
                       std::string(width, '.') + "\n",
                   "corridor.map");
}

// 256 x 256 free cells (65,536): only the first 16 steps fit the dense array.
Grid open256() {
  std::string text = "type octile\nheight 256\nwidth 256\nmap\n";
  for (int y = 0; y < 256; ++y) text += std::string(256, '.') + "\n";
  return parse_map(text, "open256.map");
}

AgentState st(int cell, std::uint8_t heading, std::uint8_t speed) { return AgentState{cell, heading, speed}; }

ModelParams params(FollowerMode mode) {
  ModelParams p;
  p.follower = mode;
  return p;
}

// Agent 0 moves from cell 2 to cell 3 (step 0: accelerate, step 1: move) and
// then holds cell 3 from step 2 on.
const Path kAgent0 = {st(2, kEast, 0), st(2, kEast, 1), st(3, kEast, 0)};

TEST(ReservationTable, ForbidBlocksEverySweptCellIncludingTheStartCell) {
  const Grid grid = corridor(8);
  MotionModel model(grid, params(FollowerMode::kForbid));
  ReservationTable table(model);
  table.reserve_path(0, kAgent0);
  // Entering the cell agent 0 leaves at step 1 is a follower collision.
  EXPECT_FALSE(table.is_step_free(1, 1, st(1, kEast, 1), st(2, kEast, 0)));
  // The same step one step later is fine (cell 2 is free at step 2).
  EXPECT_TRUE(table.is_step_free(1, 2, st(1, kEast, 1), st(2, kEast, 0)));
  // A speed-2 pass through cell 3 while agent 0 enters it.
  EXPECT_FALSE(table.is_step_free(1, 1, st(5, kWest, 2), st(3, kWest, 1)));
  // Cells far away and agent 0's own steps are free.
  EXPECT_TRUE(table.is_step_free(1, 1, st(6, kEast, 0), st(6, kEast, 1)));
  EXPECT_TRUE(table.is_step_free(0, 1, st(2, kEast, 1), st(3, kEast, 0)));
}

TEST(ReservationTable, GoalHoldBlocksTheGoalCellForever) {
  const Grid grid = corridor(8);
  for (FollowerMode mode : {FollowerMode::kForbid, FollowerMode::kAllow}) {
    MotionModel model(grid, params(mode));
    ReservationTable table(model);
    table.reserve_path(0, kAgent0);
    EXPECT_EQ(table.goal_holder(3), 0);
    EXPECT_EQ(table.goal_hold_start(3), 2);
    for (int t : {2, 3, 50, 1000}) {
      EXPECT_FALSE(table.is_step_free(1, t, st(4, kWest, 1), st(3, kWest, 0))) << t;
      EXPECT_FALSE(table.is_step_free(1, t, st(5, kWest, 2), st(3, kWest, 1))) << t;
    }
    EXPECT_TRUE(table.is_step_free(1, 0, st(4, kWest, 0), st(4, kWest, 1)));
    EXPECT_EQ(table.max_time(), 2);
    EXPECT_EQ(table.earliest_hold_time(1, 3), ReservationTable::kNever);
    EXPECT_EQ(table.earliest_hold_time(0, 3), 2);
  }
}

TEST(ReservationTable, AllowModePermitsFollowingButNotSwaps) {
  const Grid grid = corridor(8);
  MotionModel model(grid, params(FollowerMode::kAllow));
  ReservationTable table(model);
  table.reserve_path(0, kAgent0);
  // Following: entering cell 2 while agent 0 leaves it for cell 3.
  EXPECT_TRUE(table.is_step_free(1, 1, st(1, kEast, 1), st(2, kEast, 0)));
  // Swap: from cell 3 into cell 2 while agent 0 goes 2 -> 3.
  EXPECT_FALSE(table.is_step_free(1, 1, st(3, kWest, 1), st(2, kWest, 0)));
  EXPECT_EQ(table.count_conflicts(1, 1, st(3, kWest, 1), st(2, kWest, 0)), 1);
  // Entered-vs-entered: both enter cell 3 at step 1.
  EXPECT_FALSE(table.is_step_free(1, 1, st(4, kWest, 1), st(3, kWest, 0)));
  // Staying in a cell is entering it: agent 0 sits in cell 2 during step 0.
  EXPECT_FALSE(table.is_step_free(1, 0, st(1, kEast, 1), st(2, kEast, 0)));
}

TEST(ReservationTable, LastReservedStepAndEarliestHoldTime) {
  const Grid grid = corridor(8);
  MotionModel model(grid, params(FollowerMode::kForbid));
  ReservationTable table(model);
  EXPECT_EQ(table.max_time(), -1);
  // Agent 0 passes cells 0..3 at speed 2 and ends at 4 (goal-hold from step 4).
  const Path pass = {st(0, kEast, 0), st(0, kEast, 1), st(1, kEast, 2), st(3, kEast, 1),
                     st(4, kEast, 0)};
  table.reserve_path(0, pass);
  EXPECT_EQ(table.last_reserved_step(0), 1);
  EXPECT_EQ(table.last_reserved_step(2), 2);
  EXPECT_EQ(table.last_reserved_step(3), 3);
  EXPECT_EQ(table.last_reserved_step(6), -1);
  EXPECT_EQ(table.earliest_hold_time(1, 2), 3);
  EXPECT_EQ(table.earliest_hold_time(1, 6), 0);
  EXPECT_EQ(table.max_time(), 4);
}

// path_fits: every step free, and the goal-hold not crossed afterwards.
TEST(ReservationTable, PathFitsChecksEveryStepAndTheGoalHold) {
  const Grid grid = corridor(8);
  MotionModel model(grid, params(FollowerMode::kForbid));
  ReservationTable table(model);
  const Path pass = {st(0, kEast, 0), st(0, kEast, 1), st(1, kEast, 2), st(3, kEast, 1),
                     st(4, kEast, 0)};
  table.reserve_path(0, pass);
  // Resting at cell 6 all along: free, and nobody crosses 6 later.
  EXPECT_TRUE(table.path_fits(1, {st(6, kWest, 0)}));
  // Ending at cell 2 at step 0: agent 0 sweeps it at step 2, after the hold starts.
  EXPECT_FALSE(table.path_fits(1, {st(2, kWest, 0)}));
  // Resting at cell 2 until step 3 and ending there: agent 0's speed-2 step 2
  // (cells 1 -> 3) crosses it.
  EXPECT_FALSE(table.path_fits(1, {st(2, kWest, 0), st(2, kWest, 0), st(2, kWest, 0), st(2, kWest, 0)}));
  // Moving into cell 4 while agent 0 holds it from step 4 on.
  EXPECT_FALSE(table.path_fits(1, {st(6, kWest, 0), st(6, kWest, 1), st(5, kWest, 1),
                                   st(4, kWest, 0)}));
  // Agent 0's own path fits once it is out of the table.
  table.remove_path(0, pass);
  EXPECT_TRUE(table.path_fits(0, pass));
}

TEST(ReservationTable, RemovePathRestoresTheEmptyTable) {
  const Grid grid = corridor(8);
  MotionModel model(grid, params(FollowerMode::kAllow));
  ReservationTable table(model);
  const Path other = {st(6, kWest, 0), st(6, kWest, 1), st(5, kWest, 0)};
  table.reserve_path(0, kAgent0);
  table.reserve_path(1, other);
  table.remove_path(0, kAgent0);
  EXPECT_EQ(table.goal_holder(3), -1);
  EXPECT_EQ(table.last_reserved_step(2), -1);
  EXPECT_EQ(table.last_reserved_step(5), 1);
  EXPECT_EQ(table.max_time(), 2);
  EXPECT_TRUE(table.is_step_free(2, 1, st(1, kEast, 1), st(2, kEast, 0)));
  table.remove_path(1, other);
  EXPECT_EQ(table.num_entries(), 0u);
  EXPECT_EQ(table.max_time(), -1);
  table.reserve_path(0, kAgent0);
  table.clear();
  EXPECT_EQ(table.num_entries(), 0u);
  EXPECT_EQ(table.goal_holder(3), -1);
}

TEST(ReservationTable, SharedSlotsStayConservativeAndCountConflicts) {
  // Soft planners may reserve colliding paths; the owner of a slot used by
  // two agents is unknown, so both see a collision, and removal restores it.
  const Grid grid = corridor(8);
  MotionModel model(grid, params(FollowerMode::kForbid));
  ReservationTable table(model);
  const Path stay = {st(2, kEast, 0), st(2, kEast, 0), st(2, kEast, 0), st(2, 1, 0)};
  const Path leave = {st(2, kEast, 0), st(2, kEast, 1), st(3, kEast, 0)};
  table.reserve_path(0, stay);
  table.reserve_path(1, leave);  // both in cell 2 during step 0
  EXPECT_FALSE(table.is_step_free(0, 0, st(2, kEast, 0), st(2, kEast, 0)));
  EXPECT_FALSE(table.is_step_free(1, 0, st(2, kEast, 0), st(2, kEast, 1)));
  // Sweeping cells 0..2 at step 1 meets cell 2 (entered by 0, left by 1): one hit.
  EXPECT_EQ(table.count_conflicts(2, 1, st(0, kEast, 2), st(2, kEast, 1)), 1);
  table.remove_path(1, leave);
  EXPECT_TRUE(table.is_step_free(0, 0, st(2, kEast, 0), st(2, kEast, 0)));
  EXPECT_FALSE(table.is_step_free(1, 0, st(2, kEast, 0), st(2, kEast, 1)));
}

TEST(ReservationTable, CountsEveryConflictingCellOfAFastMove) {
  const Grid grid = corridor(8);
  MotionModel model(grid, params(FollowerMode::kForbid));
  ReservationTable table(model);
  // Agents 0 and 1 sit on cells 3 and 4; agent 2 sweeps 2..4 at step 0.
  table.reserve_path(0, {st(3, kEast, 0), st(3, kEast, 0), st(3, 1, 0)});
  table.reserve_path(1, {st(4, kEast, 0), st(4, kEast, 0), st(4, 1, 0)});
  EXPECT_EQ(table.count_conflicts(2, 0, st(2, kEast, 2), st(4, kEast, 1)), 2);
  EXPECT_EQ(table.count_conflicts(2, 0, st(5, kEast, 0), st(5, kEast, 1)), 0);
}

// On a map of 65,536 cells only the first 16 steps are dense (kDenseBytes);
// a path crossing that boundary is reserved, queried and removed the same
// on both sides of it.
TEST(ReservationTable, DenseAndHashedStepsAgree) {
  const Grid grid = open256();
  MotionModel model(grid, params(FollowerMode::kForbid));
  ReservationTable table(model);
  ASSERT_EQ(table.dense_steps(), 16);
  const int c = grid.cell(10, 10);
  // Agent 0 waits on c for 40 steps, accelerates (step 39), moves east (step 40).
  Path wait(40, st(c, kEast, 0));
  wait.push_back(st(c, kEast, 1));
  wait.push_back(st(c + 1, kEast, 0));
  const AgentState at_c = st(c, kEast, 0);
  for (int round = 0; round < 2; ++round) {
    table.reserve_path(0, wait);
    for (int t : {0, 15, 16, 17, 30, 38}) {
      EXPECT_FALSE(table.is_step_free(1, t, at_c, at_c)) << t;
      EXPECT_TRUE(table.is_step_free(0, t, at_c, at_c)) << t;
    }
    EXPECT_TRUE(table.is_step_free(1, 50, at_c, at_c));
    EXPECT_EQ(table.last_reserved_step(c), 40);
    EXPECT_EQ(table.max_time(), 41);
    EXPECT_GT(table.num_entries(), 0u);
    if (round == 0) {
      table.remove_path(0, wait);
    } else {
      table.clear();
    }
    EXPECT_EQ(table.num_entries(), 0u);
    EXPECT_EQ(table.last_reserved_step(c), -1);
    EXPECT_EQ(table.max_time(), -1);
    for (int t : {0, 16, 30}) EXPECT_TRUE(table.is_step_free(1, t, at_c, at_c)) << t;
  }
}

// A cell's last use is found again when the latest slot goes, whether the
// one before it is a sparse step or a dense one.
TEST(ReservationTable, LastUseFallsBackAcrossSparseAndDenseSteps) {
  const Grid grid = open256();
  MotionModel model(grid, params(FollowerMode::kForbid));
  ReservationTable table(model);
  ASSERT_EQ(table.dense_steps(), 16);
  const int c = grid.cell(10, 10);
  // Agent k waits on c, accelerates and leaves east: its last step on c is waits[k].
  const int waits[] = {6, 21, 31};
  std::vector<Path> paths;
  for (int k = 0; k < 3; ++k) {
    Path p(waits[k], st(c, kEast, 0));
    p.push_back(st(c, kEast, 1));
    p.push_back(st(c + 1, kEast, 0));
    paths.push_back(p);
    table.reserve_path(k, p);
  }
  EXPECT_EQ(table.last_reserved_step(c), 31);
  table.remove_path(2, paths[2]);
  EXPECT_EQ(table.last_reserved_step(c), 21);
  table.remove_path(1, paths[1]);
  EXPECT_EQ(table.last_reserved_step(c), 6);
  table.remove_path(0, paths[0]);
  EXPECT_EQ(table.last_reserved_step(c), -1);
  EXPECT_EQ(table.num_entries(), 0u);
}

}  // namespace
}  // namespace mawpf
