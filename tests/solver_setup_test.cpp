// The shared solver setup (src/solvers/solver_setup.*) and the behaviour it
// gives every solver alike: the same early status, a typed soc_lb, the
// thread count, the log callback, the portable shuffle.
#include "solvers/solver_setup.hpp"

#include <gtest/gtest.h>

#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "mawpf/io/scenario.hpp"
#include "mawpf/solvers/registry.hpp"
#include "mawpf/util/shuffle.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

using testing::at;
using testing::inline_map;

SolveOptions options(double limit_ms, int threads = 1) {
  SolveOptions o = testing::solve_options(/*seed=*/3, limit_ms);
  o.threads = threads;
  return o;
}

TEST(SolverSetup, EveryAgentsTableIsWarmAndTheLowerBoundIsTheSumOfCStar) {
  const Instance instance = generate_instance(testing::shared_map("random-32-32-20"), 12, ModelParams{}, 4);
  const SolveOptions o = options(30000, 2);
  SolverSetup setup(instance, o);
  ASSERT_FALSE(setup.prepare().has_value());
  DistanceTables fresh(instance);
  const std::vector<int> expected = fresh.start_distances();
  EXPECT_EQ(setup.start_distances(), expected);
  EXPECT_EQ(setup.lower_bound(), std::accumulate(expected.begin(), expected.end(), 0LL));
  const Result r = setup.make_result(SolveStatus::kSolved);
  ASSERT_TRUE(r.soc_lb.has_value());
  EXPECT_EQ(*r.soc_lb, setup.lower_bound());
  EXPECT_TRUE(r.soc_lb_exact);
  // Decreasing c*, ties by lower index.
  const std::vector<int> order = setup.default_order();
  for (std::size_t k = 1; k < order.size(); ++k) {
    const int a = order[k - 1], b = order[k];
    EXPECT_TRUE(expected[a] > expected[b] || (expected[a] == expected[b] && a < b));
  }
}

TEST(SolverSetup, EverySolverCallsAnUnreachableGoalUnsolvable) {
  const auto grid = inline_map("..@..\n..@..");
  const Instance instance = make_instance(grid, ModelParams{}, {at(*grid, 0, 0), at(*grid, 4, 1)},
                                          {at(*grid, 1, 1), at(*grid, 0, 0)});
  for (const std::string& solver : solver_names()) {
    const Result r = solve(solver, instance, options(5000));
    EXPECT_EQ(r.status, SolveStatus::kUnsolvable) << solver;
    EXPECT_FALSE(r.soc_lb.has_value()) << solver;
    EXPECT_TRUE(r.plan.empty()) << solver;
  }
}

TEST(SolverSetup, EverySolverReportsTheExactLowerBoundAndTimesOutAlike) {
  const Instance instance = generate_instance(testing::shared_map("empty-32-32"), 6, ModelParams{}, 2);
  DistanceTables tables(instance);
  const long long lb = tables.lower_bound();
  for (const std::string& solver : solver_names()) {
    const Result r = solve(solver, instance, options(30000));
    testing::expect_solved_and_valid(instance, r);
    ASSERT_TRUE(r.soc_lb.has_value()) << solver;
    EXPECT_EQ(*r.soc_lb, lb) << solver;
    EXPECT_TRUE(r.soc_lb_exact) << solver;
    EXPECT_EQ(r.stats.find("soc_lb"), nullptr) << solver;  // typed, not a string stat
    const Result late = solve(solver, instance, options(0));
    EXPECT_EQ(late.status, SolveStatus::kTimeout) << solver;
  }
}

TEST(SolverSetup, TheThreadCountDoesNotChangeThePlan) {
  const Instance instance = generate_instance(testing::shared_map("room-32-32-4"), 10, ModelParams{}, 7);
  EXPECT_GE(default_threads(), 1);
  const SolveOptions defaults;
  EXPECT_EQ(defaults.threads, default_threads());
  for (const std::string& solver : solver_names()) {
    const Result one = solve(solver, instance, options(30000, 1));
    const Result three = solve(solver, instance, options(30000, 3));
    testing::expect_solved_and_valid(instance, one);
    EXPECT_EQ(one.plan, three.plan) << solver;
  }
}

TEST(SolverSetup, ProgressLinesGoToTheLogCallbackOnly) {
  const Instance instance = generate_instance(testing::shared_map("empty-32-32"), 6, ModelParams{}, 2);
  SolveOptions o = options(30000);
  o.verbosity = 1;
  EXPECT_FALSE(o.logs(1));  // no callback: nowhere to write
  std::vector<std::string> lines;
  o.log = [&](std::string_view line) { lines.emplace_back(line); };
  EXPECT_TRUE(o.logs(1));
  EXPECT_FALSE(o.logs(2));
  const Result r = solve("lns2", instance, o);
  testing::expect_solved_and_valid(instance, r);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("lns2: solved after ", 0), 0u) << lines[0];
}

TEST(JointPlan, ShorterPathsHoldTheirLastStateAndCostsIgnoreTheRest) {
  const auto grid = inline_map("....");
  const Path a = {at(*grid, 0, 0), at(*grid, 0, 0, 0, 1), at(*grid, 1, 0)};
  const Path b = {at(*grid, 3, 0)};
  const std::vector<Config> plan = joint_plan({a, b});
  ASSERT_EQ(plan.size(), 3u);
  for (const Config& q : plan) EXPECT_EQ(q[1], b[0]);
  EXPECT_EQ(plan[2][0], a[2]);
  EXPECT_EQ(path_cost(a), 2);
  EXPECT_EQ(path_cost(b), 0);
  EXPECT_EQ(path_cost({a[0], a[1], a[2], a[2], a[2]}), 2);
}

TEST(PortableShuffle, FixedPermutationPerSeedOnEveryStandardLibrary) {
  // Fisher-Yates on the raw generator output: the permutation is a function
  // of the seed alone (std::mt19937_64's output sequence is standardised),
  // so it is pinned here, and matches the loop written out.
  std::vector<int> v(10);
  std::iota(v.begin(), v.end(), 0);
  std::mt19937_64 rng(42);
  std::vector<int> manual = v;
  std::mt19937_64 check(42);
  for (std::size_t i = manual.size(); i > 1; --i) std::swap(manual[i - 1], manual[check() % i]);
  portable_shuffle(v, rng);
  EXPECT_EQ(v, manual);
  EXPECT_EQ(v, (std::vector<int>{1, 7, 9, 0, 3, 8, 4, 2, 5, 6}));
  EXPECT_EQ(rng(), check());  // one draw per swap, no more
  std::vector<int> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  for (int k = 0; k < 10; ++k) EXPECT_EQ(sorted[k], k);
}

}  // namespace
}  // namespace mawpf
