// Pairwise collisions of SPEC 4 (both follower modes, goal-holds), the
// collision graph and the path pool, cross-checked against the validator.
#include "solvers/lns2/collision_graph.hpp"

#include <gtest/gtest.h>

#include <random>

#include "mawpf/model/instance.hpp"
#include "mawpf/validate/validator.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

using testing::at;

// Trot = 2: heading index 0 = east, 2 = north, 4 = west, 6 = south.
constexpr int kEast = 0, kWest = 4, kSouth = 6;

ModelParams mode(FollowerMode follower) {
  ModelParams p;
  p.follower = follower;
  return p;
}

// Joint plan Q_0..Q_k of the paths (each padded with its last state).
std::vector<Config> joint(const std::vector<Path>& paths) {
  std::size_t k = 1;
  for (const Path& p : paths) k = std::max(k, p.size());
  std::vector<Config> plan(k, Config(paths.size()));
  for (std::size_t t = 0; t < k; ++t) {
    for (std::size_t i = 0; i < paths.size(); ++i)
      plan[t][i] = paths[i][std::min(t, paths[i].size() - 1)];
  }
  return plan;
}

// The validator's verdict on the paths as a plan (starts = first states, goals = last states).
ValidationReport validate_paths(const std::shared_ptr<const Grid>& grid, FollowerMode follower,
                                const std::vector<Path>& paths) {
  Config starts, goals;
  for (const Path& p : paths) {
    starts.push_back(p.front());
    goals.push_back(p.back());
  }
  const Instance instance = make_instance(grid, mode(follower), starts, goals);
  return validate_plan(instance, joint(paths));
}

// Checks first_collision on one pair against `expected` and against the validator.
void expect_pair(const std::shared_ptr<const Grid>& grid, FollowerMode follower, const Path& a,
                 const Path& b, bool expected) {
  const MotionModel model(*grid, mode(follower));
  const int step = first_collision(model, a, b);
  EXPECT_EQ(step >= 0, expected) << "follower=" << to_string(follower);
  EXPECT_EQ(first_collision(model, b, a), step) << "symmetric";
  const ValidationReport report = validate_paths(grid, follower, {a, b});
  EXPECT_EQ(report.valid(), step < 0) << (report.valid() ? "" : report.violation->message);
  if (!report.valid() && step >= 0) {
    EXPECT_EQ(report.violation->step, step);
  }
}

class CollisionGraphPairs : public ::testing::Test {
 protected:
  std::shared_ptr<const Grid> grid = testing::inline_map(".....\n.....\n.....\n.....\n.....");
  AgentState s(int x, int y, int h, int v = 0) const { return at(*grid, x, y, h, v); }
};

TEST_F(CollisionGraphPairs, VertexCollisionInBothModes) {
  // A drives east along row 2, B south along column 2: both enter (2,2) at step 2.
  const Path a = {s(0, 2, kEast),    s(0, 2, kEast, 1), s(1, 2, kEast, 1),
                  s(2, 2, kEast, 1), s(3, 2, kEast, 1), s(4, 2, kEast)};
  const Path b = {s(2, 0, kSouth),    s(2, 0, kSouth, 1), s(2, 1, kSouth, 1),
                  s(2, 2, kSouth, 1), s(2, 3, kSouth, 1), s(2, 4, kSouth)};
  for (FollowerMode m : {FollowerMode::kForbid, FollowerMode::kAllow})
    expect_pair(grid, m, a, b, true);
  const MotionModel model(*grid, mode(FollowerMode::kAllow));
  EXPECT_EQ(first_collision(model, a, b), 2);
}

TEST_F(CollisionGraphPairs, SwapCollisionInBothModes) {
  const Path a = {s(0, 0, kEast), s(0, 0, kEast, 1), s(1, 0, kEast)};
  const Path b = {s(1, 0, kWest), s(1, 0, kWest, 1), s(0, 0, kWest)};
  for (FollowerMode m : {FollowerMode::kForbid, FollowerMode::kAllow})
    expect_pair(grid, m, a, b, true);
}

TEST_F(CollisionGraphPairs, FollowingIsACollisionOnlyUnderForbid) {
  // B enters (1,0) in the step in which A leaves it.
  const Path a = {s(1, 0, kEast), s(1, 0, kEast, 1), s(2, 0, kEast)};
  const Path b = {s(0, 0, kEast), s(0, 0, kEast, 1), s(1, 0, kEast)};
  expect_pair(grid, FollowerMode::kForbid, a, b, true);
  expect_pair(grid, FollowerMode::kAllow, a, b, false);
}

TEST_F(CollisionGraphPairs, FastSweepThroughAnOccupiedCell) {
  // B at speed 2 sweeps (1,1), (2,1), (3,1) in one step; A waits at (2,1).
  const Path a = {s(2, 1, kSouth), s(2, 1, kSouth), s(2, 1, kSouth)};
  const Path b = {s(0, 1, kEast), s(0, 1, kEast, 1), s(1, 1, kEast, 2), s(3, 1, kEast, 1),
                  s(4, 1, kEast)};
  for (FollowerMode m : {FollowerMode::kForbid, FollowerMode::kAllow})
    expect_pair(grid, m, a, b, true);
}

TEST_F(CollisionGraphPairs, GoalHoldCrossing) {
  // A reaches its goal (1,2) at t = 2 and holds it; B drives through (1,2) at step 3.
  const Path a = {s(0, 2, kEast), s(0, 2, kEast, 1), s(1, 2, kEast)};
  const Path b = {s(1, 0, kSouth),    s(1, 0, kSouth),    s(1, 0, kSouth, 1), s(1, 1, kSouth, 1),
                  s(1, 2, kSouth, 1), s(1, 3, kSouth, 1), s(1, 4, kSouth)};
  for (FollowerMode m : {FollowerMode::kForbid, FollowerMode::kAllow})
    expect_pair(grid, m, a, b, true);
  const MotionModel model(*grid, mode(FollowerMode::kForbid));
  EXPECT_EQ(first_collision(model, a, b), 3);
}

TEST_F(CollisionGraphPairs, PassingBeforeTheGoalIsReachedIsFine) {
  // B crosses (1,2) during steps 2-3 and is gone before A arrives there at t = 6.
  const Path a = {s(0, 2, kEast), s(0, 2, kEast),    s(0, 2, kEast), s(0, 2, kEast),
                  s(0, 2, kEast), s(0, 2, kEast, 1), s(1, 2, kEast)};
  const Path b = {s(1, 0, kSouth),    s(1, 0, kSouth, 1), s(1, 1, kSouth, 1),
                  s(1, 2, kSouth, 1), s(1, 3, kSouth, 1), s(1, 4, kSouth)};
  for (FollowerMode m : {FollowerMode::kForbid, FollowerMode::kAllow})
    expect_pair(grid, m, a, b, false);
}

// A random legal path: random successors (dead ends excluded), then the stop path.
Path random_path(const MotionModel& model, AgentState start, int steps, std::mt19937_64& rng) {
  Path p = {start};
  for (int k = 0; k < steps; ++k) {
    std::vector<AgentState> next;
    model.for_each_successor(p.back(), [&](const AgentState& s) {
      if (model.stop_path_is_free(s)) next.push_back(s);
    });
    p.push_back(next[rng() % next.size()]);
  }
  for (const AgentState& s : model.stop_path(p.back())) p.push_back(s);
  return p;
}

TEST(CollisionGraph, RandomPlansAgreeWithTheValidator) {
  const auto grid = testing::inline_map("......\n.@....\n...@..\n......\n..@...\n......");
  std::mt19937_64 rng(7);
  int invalid = 0;
  for (FollowerMode m : {FollowerMode::kForbid, FollowerMode::kAllow}) {
    const MotionModel model(*grid, mode(m));
    for (int trial = 0; trial < 300; ++trial) {
      std::vector<int> cells;
      for (int c = 0; c < grid->num_cells(); ++c)
        if (grid->passable(c)) cells.push_back(c);
      std::vector<Path> paths;
      for (int i = 0; i < 3; ++i) {
        const std::size_t k = rng() % cells.size();
        const AgentState start{cells[k], static_cast<std::uint8_t>(2 * (rng() % 4)), 0};
        cells.erase(cells.begin() + static_cast<long>(k));  // distinct starts
        paths.push_back(random_path(model, start, static_cast<int>(rng() % 8), rng));
      }
      PathPool pool(model, 3);
      for (int i = 0; i < 3; ++i) pool.set_path(i, paths[i]);
      const CollisionGraph graph = pool.build_graph();
      int first = -1;
      for (int i = 0; i < 3; ++i) {
        for (int j = i + 1; j < 3; ++j) {
          const int step = first_collision(model, paths[i], paths[j]);
          EXPECT_EQ(graph.has_edge(i, j), step >= 0);
          if (step >= 0 && (first < 0 || step < first)) first = step;
        }
      }
      const ValidationReport report = validate_paths(grid, m, paths);
      ASSERT_EQ(report.valid(), graph.num_pairs() == 0)
          << (report.valid() ? "" : report.violation->message);
      if (!report.valid()) {
        ++invalid;
        EXPECT_EQ(report.violation->step, first) << report.violation->message;
      }
    }
  }
  EXPECT_GT(invalid, 50);   // the sample exercises collisions
  EXPECT_LT(invalid, 550);  // and collision-free plans
}

TEST(CollisionGraph, EdgesComponentsAndIsolation) {
  CollisionGraph g(6);
  g.add_edge(0, 1);
  g.add_edge(1, 2);
  g.add_edge(1, 0);  // duplicate
  g.add_edge(4, 5);
  EXPECT_EQ(g.num_pairs(), 3);
  EXPECT_EQ(g.component(2), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(g.component(3), (std::vector<int>{3}));
  EXPECT_EQ(g.colliding_agents(), (std::vector<int>{0, 1, 2, 4, 5}));
  g.isolate(1);
  EXPECT_EQ(g.num_pairs(), 1);
  EXPECT_FALSE(g.has_edge(0, 1));
  EXPECT_TRUE(g.has_edge(5, 4));
  g.remove_edge(4, 5);
  EXPECT_EQ(g.num_pairs(), 0);
  EXPECT_TRUE(g.colliding_agents().empty());
}

TEST(CollisionGraph, PoolQueriesMatchBruteForce) {
  const auto grid = testing::inline_map(".......\n.......\n.......\n.......");
  const MotionModel model(*grid, mode(FollowerMode::kForbid));
  std::mt19937_64 rng(3);
  PathPool pool(model, 8);
  std::vector<Path> paths;
  for (int i = 0; i < 8; ++i) {
    paths.push_back(random_path(model, AgentState{i * 3, 0, 0}, 6, rng));
    pool.set_path(i, paths[i]);
  }
  pool.set_path(2, random_path(model, AgentState{6, 0, 0}, 9, rng));  // re-indexing a replaced path
  paths[2] = pool.path(2);
  for (int i = 0; i < 8; ++i) {
    std::vector<int> expected;
    for (int j = 0; j < 8; ++j) {
      if (j != i && first_collision(model, paths[i], paths[j]) >= 0) expected.push_back(j);
    }
    EXPECT_EQ(pool.colliding_with(i), expected) << "agent " << i;
  }
  const Path taken = pool.take_path(5);
  EXPECT_EQ(taken, paths[5]);
  EXPECT_FALSE(pool.has_path(5));
  for (int i = 0; i < 8; ++i) {
    const auto others = pool.colliding_with(i);
    EXPECT_EQ(std::count(others.begin(), others.end(), 5), 0);
  }
  EXPECT_EQ(pool.makespan(), [&] {
    std::size_t m = 1;
    for (int i = 0; i < 8; ++i)
      if (i != 5) m = std::max(m, paths[i].size());
    return static_cast<int>(m) - 1;
  }());
}

}  // namespace
}  // namespace mawpf
