#include "mawpf/solvers/lacam.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "solvers/pibt/pibt_generator.hpp"
#include "mawpf/io/scenario.hpp"
#include "mawpf/validate/validator.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

using testing::at;
using testing::inline_map;
using testing::shared_map;

constexpr int kEast = 0, kWest = 4;  // heading indices at Trot = 2

ModelParams model(FollowerMode mode = FollowerMode::kForbid) {
  ModelParams p;
  p.follower = mode;
  return p;
}

SolveOptions options(std::uint64_t seed, double limit_ms = 30000) {
  return testing::solve_options(seed, limit_ms);
}

constexpr auto expect_valid = testing::expect_solved_and_valid;

// Two agents swap ends of a corridor; the only passing place is a one-cell
// pocket below the middle of the corridor.
Instance pocket_instance(FollowerMode mode = FollowerMode::kForbid) {
  auto grid = inline_map(".......\n@@@.@@@");
  return make_instance(grid, model(mode), {at(*grid, 0, 0, kEast), at(*grid, 6, 0, kWest)},
                       {at(*grid, 6, 0, kEast), at(*grid, 0, 0, kWest)});
}

// Two agents that must swap in a 1x3 corridor: no solution exists.
Instance corridor_swap_instance() {
  auto grid = inline_map("...");
  return make_instance(grid, model(), {at(*grid, 0, 0, kEast), at(*grid, 2, 0, kWest)},
                       {at(*grid, 2, 0, kEast), at(*grid, 0, 0, kWest)});
}

TEST(Lacam, SolvesSharedMapsInBothFollowerModes) {
  const std::vector<std::pair<std::string, int>> cases = {{"empty-32-32", 60},
                                                          {"random-32-32-20", 50},
                                                          {"maze-32-32-4", 10},
                                                          {"room-32-32-4", 30},
                                                          {"warehouse-10-20-10-2-1", 60}};
  for (FollowerMode mode : {FollowerMode::kForbid, FollowerMode::kAllow}) {
    for (const auto& [map, n] : cases) {
      SCOPED_TRACE(map + " follower=" + to_string(mode));
      Instance instance = generate_instance(shared_map(map), n, model(mode), 3);
      // 120 s, not 30: the whole test takes about 2 s in a Release build, but under TSan
      // warehouse-10-20-10-2-1 alone took 40 s (its width-one aisles; the push limit made this
      // instance 1.9 s instead of 0.5 s in Release, other seeds faster).
      const Result r = lacam::solve(instance, options(3, 120000));
      expect_valid(instance, r);
      for (const char* key : {"hl_nodes", "ll_nodes", "generator_calls", "generator_failures"}) {
        EXPECT_NE(r.stats.find(key), nullptr) << key;
      }
    }
  }
}

TEST(Lacam, SolvesThePocketSwapThatGreedyPibtCannot) {
  for (FollowerMode mode : {FollowerMode::kForbid, FollowerMode::kAllow}) {
    SCOPED_TRACE(to_string(mode));
    const Instance instance = pocket_instance(mode);
    const Result greedy = pibt::solve(instance, options(0, 500));
    EXPECT_NE(greedy.status, SolveStatus::kSolved);
    expect_valid(instance, lacam::solve(instance, options(0)));
  }
}

TEST(Lacam, ProvesTheCorridorSwapUnsolvable) {
  const Instance instance = corridor_swap_instance();
  const Result r = lacam::solve(instance, options(0));
  EXPECT_EQ(r.status, SolveStatus::kUnsolvable);
  EXPECT_TRUE(r.plan.empty());
  SolveOptions macro = options(0);
  macro.params.lacam.macro = true;
  EXPECT_EQ(lacam::solve(instance, macro).status, SolveStatus::kUnsolvable);
}

TEST(Lacam, MacroModeSolvesThePocketSwap) {
  const Instance instance = pocket_instance();
  SolveOptions o = options(1);
  o.params.lacam.macro = true;
  expect_valid(instance, lacam::solve(instance, o));
}

// A node's first expansion commits Q_1..Q_K as one edge: the plan has more
// steps than the search has nodes, and backtracking unpacks the edges into a
// valid plan. With K = 1 every plan step is a node of its own.
TEST(Lacam, CommitsSeveralStepsPerFirstExpansion) {
  Instance instance = generate_instance(shared_map("warehouse-10-20-10-2-2"), 150, model(), 5);
  for (const int k : {1, 3}) {
    SCOPED_TRACE("commit_steps=" + std::to_string(k));
    SolveOptions o = options(5, 60000);
    o.params.lacam.commit_steps = k;
    const Result r = lacam::solve(instance, o);
    expect_valid(instance, r);
    ASSERT_EQ(r.status, SolveStatus::kSolved);
    ASSERT_NE(r.stats.find("hl_nodes"), nullptr);
    const long long hl_nodes = std::stoll(*r.stats.find("hl_nodes"));
    const long long makespan = static_cast<long long>(r.plan.size()) - 1;
    EXPECT_EQ(*r.stats.find("commit_steps"), std::to_string(k));
    if (k == 1) {
      EXPECT_GT(hl_nodes, makespan);
    } else {
      EXPECT_LT(hl_nodes, makespan);
    }
  }
}

// Auto commits one step on maps of width-one aisles (where two lost runs)
// and with short horizons, two elsewhere; an explicit K is kept.
TEST(Lacam, CommitStepsAutoIsOneOnWidthOneAisles) {
  EXPECT_GT(shared_map("warehouse-10-20-10-2-1")->corridor_share(), LacamParams::kCorridorShare);
  EXPECT_LT(shared_map("warehouse-10-20-10-2-2")->corridor_share(), LacamParams::kCorridorShare);
  EXPECT_LT(shared_map("room-32-32-4")->corridor_share(), LacamParams::kCorridorShare);
  EXPECT_DOUBLE_EQ(inline_map("...\n...")->corridor_share(), 0.0);
  EXPECT_DOUBLE_EQ(inline_map("@.@\n@.@\n@.@")->corridor_share(), 1.0 / 3.0);  // only the middle cell
  EXPECT_EQ(resolved_commit_steps(-1, 0.43, 6, 2), 1);
  EXPECT_EQ(resolved_commit_steps(-1, 0.0, 6, 2), 2);
  EXPECT_EQ(resolved_commit_steps(-1, 0.0, 5, 2), 2);
  EXPECT_EQ(resolved_commit_steps(-1, 0.0, 4, 2), 1);  // two steps left: no more than braking takes
  EXPECT_EQ(resolved_commit_steps(-1, 0.0, 3, 2), 1);
  EXPECT_EQ(resolved_commit_steps(-1, 0.0, 3, 1), 1);
  EXPECT_EQ(resolved_commit_steps(3, 0.43, 6, 2), 3);
  Instance instance = generate_instance(shared_map("warehouse-10-20-10-2-1"), 20, model(), 2);
  const Result r = lacam::solve(instance, options(2));
  expect_valid(instance, r);
  ASSERT_NE(r.stats.find("commit_steps"), nullptr);
  EXPECT_EQ(*r.stats.find("commit_steps"), "1");
}

// A large fleet's first expansions commit L - Vmax configurations while more
// than far_commit_share of the node's agents are away from their goals, the
// auto K after that; smaller fleets and width-one aisles keep the auto K.
TEST(Lacam, FarCommitStepsWhileMostAgentsAreAway) {
  LacamParams p;
  EXPECT_EQ(resolved_far_commit_steps(p, 4999, 0.0, 6, 2, 2), 0);
  EXPECT_EQ(resolved_far_commit_steps(p, 5000, 0.0, 6, 2, 2), 4);
  EXPECT_EQ(resolved_far_commit_steps(p, 5000, 0.43, 6, 2, 1), 0);
  EXPECT_EQ(resolved_far_commit_steps(p, 5000, 0.0, 3, 2, 1), 1);  // never below the near K
  p.far_commit_steps = 3;
  EXPECT_EQ(resolved_far_commit_steps(p, 10, 0.43, 6, 2, 1), 3);
  p.far_commit_steps = 0;
  EXPECT_EQ(resolved_far_commit_steps(p, 5000, 0.0, 6, 2, 2), 0);

  Instance instance = generate_instance(shared_map("warehouse-10-20-10-2-2"), 150, model(), 5);
  SolveOptions o = options(5, 60000);
  o.params.lacam.far_commit_min_agents = 100;
  const Result far = lacam::solve(instance, o);
  expect_valid(instance, far);
  ASSERT_NE(far.stats.find("far_commits"), nullptr);
  EXPECT_EQ(*far.stats.find("far_commit_steps"), "4");
  const long long far_commits = std::stoll(*far.stats.find("far_commits"));
  EXPECT_GT(far_commits, 0);
  // Never all first expansions: the last half of the agents reach their goals under the near K.
  EXPECT_LT(far_commits, std::stoll(*far.stats.find("hl_nodes")) - 1);
  o.params.lacam.far_commit_min_agents = 5000;
  const Result near = lacam::solve(instance, o);
  expect_valid(instance, near);
  EXPECT_EQ(*near.stats.find("far_commit_steps"), "0");
  EXPECT_EQ(*near.stats.find("far_commits"), "0");
}

TEST(Lacam, SameSeedSamePlan) {
  Instance instance = generate_instance(shared_map("random-32-32-20"), 60, model(), 8);
  const Result a = lacam::solve(instance, options(4));
  const Result b = lacam::solve(instance, options(4));
  ASSERT_EQ(a.status, SolveStatus::kSolved);
  EXPECT_EQ(a.plan, b.plan);
  EXPECT_EQ(*a.stats.find("hl_nodes"), *b.stats.find("hl_nodes"));
}

TEST(Lacam, SolvesRandom64With150Agents) {
  Instance instance = generate_instance(shared_map("random-64-64-20"), 150, model(), 11);
  expect_valid(instance, lacam::solve(instance, options(11, 60000)));
}

TEST(Lacam, HonoursTheDeadline) {
  Instance instance = generate_instance(shared_map("random-64-64-20"), 400, model(), 12);
  const Deadline probe;
  const Result r = lacam::solve(instance, options(12, 50));
  if (r.status != SolveStatus::kSolved) {
    EXPECT_EQ(r.status, SolveStatus::kTimeout);
    EXPECT_TRUE(r.plan.empty());
  }
  EXPECT_LT(probe.elapsed_ms(), 1000);
}


// The scalable heuristic (capped tables, exact c*_i by A*): valid plans, the
// same exact soc_lb as with exact tables, the radius reported, and the same
// seed giving the same plan.
TEST(Lacam, CappedTablesSolveWithTheExactLowerBound) {
  Instance instance = generate_instance(shared_map("warehouse-10-20-10-2-2"), 40, model(), 5);
  SolveOptions exact = options(5), capped = options(5);
  exact.params.tables.exact_radius = 0;
  capped.params.tables.exact_radius = 8;
  const Result a = lacam::solve(instance, exact);
  const Result b = lacam::solve(instance, capped);
  const Result c = lacam::solve(instance, capped);
  expect_valid(instance, a);
  expect_valid(instance, b);
  ASSERT_TRUE(a.soc_lb && b.soc_lb);
  EXPECT_EQ(*a.soc_lb, *b.soc_lb);
  EXPECT_TRUE(b.soc_lb_exact);
  EXPECT_EQ(*b.stats.find("exact_radius"), "8");
  EXPECT_EQ(*a.stats.find("exact_radius"), "0");
  EXPECT_EQ(b.plan, c.plan);
}

// Parallel searches (src/solvers/lacam/parallel_searches.hpp) over capped
// tables: one plan per seed and --threads however fast each thread runs,
// every plan valid, the unsolvable proof kept; one search with exact tables
// or --parallel-searches 1.
SolveOptions parallel_options(std::uint64_t seed) {
  SolveOptions o = options(seed);
  o.threads = 2;
  o.params.tables.exact_radius = 8;
  return o;
}

// Lane guidance (search/lane_guidance.hpp) shapes only the capped tables'
// estimate: plans stay valid and seeded, soc_lb is the same, and the auto
// rule turns it on for dense fleets only (here at 1/64 of the passable cells,
// so that the instance stays small enough for the sanitizer builds).
TEST(Lacam, LaneGuidanceKeepsPlansValidAndTheLowerBound) {
  const auto grid = shared_map("warehouse-10-20-10-2-2");
  SolveOptions off = parallel_options(2), on = parallel_options(2);
  off.params.tables.lanes = LaneMode::kOff;
  on.params.tables.lane_auto_density = 1.0 / 64;
  const int dense = static_cast<int>(grid->num_passable() * on.params.tables.lane_auto_density) + 1;
  Instance instance = generate_instance(grid, dense, model(), 2);
  const Result a = lacam::solve(instance, off);
  const Result b = lacam::solve(instance, on);  // auto: dense enough
  const Result c = lacam::solve(instance, on);
  expect_valid(instance, a);
  expect_valid(instance, b);
  EXPECT_EQ(testing::stat(a, "lane_cells"), 0);
  EXPECT_GT(testing::stat(b, "lane_cells"), 1000);
  ASSERT_TRUE(a.soc_lb && b.soc_lb);
  EXPECT_EQ(*a.soc_lb, *b.soc_lb);
  EXPECT_NE(a.plan, b.plan);
  EXPECT_EQ(b.plan, c.plan);
  // Below the density, auto is off; on forces it.
  Instance sparse = generate_instance(grid, dense / 4, model(), 2);
  EXPECT_EQ(testing::stat(lacam::solve(sparse, on), "lane_cells"), 0);
  on.params.tables.lanes = LaneMode::kOn;
  const Result forced = lacam::solve(sparse, on);
  expect_valid(sparse, forced);
  EXPECT_GT(testing::stat(forced, "lane_cells"), 1000);
}

TEST(Lacam, ParallelSearchesGiveOnePlanPerSeed) {
  for (const std::uint64_t seed : {1, 2, 3}) {
    SCOPED_TRACE(seed);
    Instance instance = generate_instance(shared_map("warehouse-10-20-10-2-2"), 150, model(), seed);
    const Result a = lacam::solve(instance, parallel_options(seed));
    const Result b = lacam::solve(instance, parallel_options(seed));
    expect_valid(instance, a);
    ASSERT_NE(a.stats.find("parallel_searches"), nullptr);
    EXPECT_EQ(*a.stats.find("parallel_searches"), "2");
    EXPECT_EQ(a.plan, b.plan);
    EXPECT_EQ(*a.stats.find("parallel_winner"), *b.stats.find("parallel_winner"));
  }
}

TEST(Lacam, ParallelSearchesKeepTheUnsolvableProof) {
  const Instance instance = corridor_swap_instance();
  EXPECT_EQ(lacam::solve(instance, parallel_options(1)).status, SolveStatus::kUnsolvable);
}

TEST(Lacam, OneSearchWithExactTablesOrWhenAsked) {
  Instance instance = generate_instance(shared_map("warehouse-10-20-10-2-2"), 60, model(), 4);
  SolveOptions exact = parallel_options(4), one = parallel_options(4);
  exact.params.tables.exact_radius = 0;
  one.params.lacam.parallel_searches = 1;
  SolveOptions huge = parallel_options(4);  // a state graph "too large" for a second generator
  huge.params.lacam.parallel_searches_max_states = instance.model->num_states() - 1;
  for (const SolveOptions& o : {exact, one, huge}) {
    const Result r = lacam::solve(instance, o);
    expect_valid(instance, r);
    EXPECT_EQ(r.stats.find("parallel_searches"), nullptr);
  }
}
}  // namespace
}  // namespace mawpf
