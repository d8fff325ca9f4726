// Anytime LaCAM (--anytime): LaCAM* continuation, LNS refinement, both.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <numeric>
#include <string>

#include "mawpf/io/scenario.hpp"
#include "mawpf/search/distance_table.hpp"
#include "mawpf/search/reservation_table.hpp"
#include "mawpf/search/space_time_astar.hpp"
#include "mawpf/solvers/lacam.hpp"
#include "mawpf/validate/validator.hpp"
#include "solvers/lacam/lacam_star.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

constexpr auto expect_valid = testing::expect_solved_and_valid;

Instance generated(const std::string& map, int agents, std::uint64_t seed) {
  return generate_instance(testing::shared_map(map), agents, ModelParams{}, seed);
}

SolveOptions anytime_options(std::uint64_t seed, AnytimeMode mode, int rounds) {
  SolveOptions o = testing::solve_options(seed, 60000);
  o.params.lacam.anytime = true;
  o.params.lacam.anytime_mode = mode;
  o.params.lacam.anytime_iterations = rounds;
  return o;
}

using testing::soc;
using testing::stat;

// --anytime changes nothing before the first solution: same SoC, and in
// refine mode (no LaCAM* bookkeeping) the very same search effort; the final
// plan is valid and no worse.
TEST(LacamAnytime, FirstSolutionUnchangedAndNeverWorse) {
  const Instance instance = generated("random-32-32-20", 60, 4);
  const Result plain = lacam::solve(instance, testing::solve_options(4, 60000));
  expect_valid(instance, plain);
  for (AnytimeMode mode : {AnytimeMode::kStar, AnytimeMode::kRefine, AnytimeMode::kBoth}) {
    SCOPED_TRACE(static_cast<int>(mode));
    const Result r = lacam::solve(instance, anytime_options(4, mode, 60));
    expect_valid(instance, r);
    EXPECT_EQ(stat(r, "first_solution_soc"), soc(instance, plain));
    EXPECT_LE(soc(instance, r), soc(instance, plain));
    EXPECT_EQ(stat(r, "anytime_rounds"), 60);
    const std::string* curve = r.stats.find("soc_over_time");
    ASSERT_NE(curve, nullptr);
    EXPECT_NE(curve->find(":" + std::to_string(soc(instance, plain))), std::string::npos);
    if (mode == AnytimeMode::kRefine) {
      EXPECT_EQ(stat(r, "hl_nodes"), stat(plain, "hl_nodes"));
      EXPECT_EQ(stat(r, "pibt_calls"), stat(plain, "pibt_calls"));
      EXPECT_GT(stat(r, "refine_iterations"), 0);
    }
  }
}

// A run bounded by rounds is reproducible, and refinement does improve
// LaCAM's first plan on a crowded map.
TEST(LacamAnytime, SameSeedSamePlanAndRefinementImproves) {
  const Instance instance = generated("random-32-32-20", 70, 2);
  const SolveOptions o = anytime_options(9, AnytimeMode::kBoth, 150);
  const Result a = lacam::solve(instance, o);
  const Result b = lacam::solve(instance, o);
  expect_valid(instance, a);
  EXPECT_EQ(a.plan, b.plan);
  EXPECT_EQ(stat(a, "refine_improvements"), stat(b, "refine_improvements"));
  EXPECT_LT(soc(instance, a), stat(a, "first_solution_soc"));
  EXPECT_GT(stat(a, "refine_improvements"), 0);
}

// The refinement options measured in anytime4 (off by default): adaptive
// neighbourhood sizes, a least share per kind, repeating a seed that gained,
// ending an iteration whose seed kept its path; and without the blockers
// neighbourhood (on by default). Each gives a valid plan no worse than the
// first, the same for the same seed; the work curve is written, and the
// per-kind counts name blockers exactly when it is on.
TEST(LacamAnytime, RefinementOptionsStayValidAndReproducible) {
  const Instance instance = generated("random-32-32-20", 70, 2);
  for (int variant = 0; variant < 5; ++variant) {
    SCOPED_TRACE(variant);
    SolveOptions o = anytime_options(9, AnytimeMode::kRefine, 150);
    LacamParams& p = o.params.lacam;
    if (variant == 0) p.refine_size_levels = 3;
    if (variant == 1) p.refine_kind_share = 0.1;
    if (variant == 2) p.refine_repeat_seed = true;
    if (variant == 3) p.refine_skip_unchanged = true;
    if (variant == 4) p.refine_blockers = false;
    const Result a = lacam::solve(instance, o);
    const Result b = lacam::solve(instance, o);
    expect_valid(instance, a);
    EXPECT_EQ(a.plan, b.plan);
    EXPECT_LT(soc(instance, a), stat(a, "first_solution_soc"));
    if (variant == 0) {
      const std::string* weights = a.stats.find("refine_weights");
      ASSERT_NE(weights, nullptr);
      EXPECT_NE(weights->find("size8:"), std::string::npos);
    }
    if (variant == 3) {
      EXPECT_GT(stat(a, "refine_unchanged"), 0);
    }
    EXPECT_GE(stat(a, "refine_wasted_expansions"), 0);
    const std::string* kinds = a.stats.find("refine_kinds");
    ASSERT_NE(kinds, nullptr);
    EXPECT_EQ(kinds->find("blockers:") != std::string::npos, variant != 4) << *kinds;
  }
}

// Threshold acceptance (refine_anneal): the current plan may get worse, but
// the plan returned is the best one seen (the last and lowest point of the
// curve), valid, and the same for the same seed.
TEST(LacamAnytime, AnnealingReturnsTheBestPlan) {
  const Instance instance = generated("random-32-32-20", 70, 2);
  SolveOptions o = anytime_options(5, AnytimeMode::kRefine, 300);
  o.params.lacam.refine_anneal = 3.0;
  const Result a = lacam::solve(instance, o);
  const Result b = lacam::solve(instance, o);
  expect_valid(instance, a);
  EXPECT_EQ(a.plan, b.plan);
  EXPECT_GT(stat(a, "refine_worsenings"), 0);
  const std::string* curve = a.stats.find("soc_over_time");
  ASSERT_NE(curve, nullptr);
  long long lowest = stat(a, "first_solution_soc"), last = lowest;
  for (std::size_t k = curve->find(':'); k != std::string::npos; k = curve->find(':', k + 1)) {
    last = std::stoll(curve->substr(k + 1));
    lowest = std::min(lowest, last);
  }
  EXPECT_EQ(soc(instance, a), lowest);
  EXPECT_EQ(last, lowest);
  EXPECT_LT(soc(instance, a), stat(a, "first_solution_soc"));
}

// LaCAM* alone: with rewiring and pruning the search ends (the stack empties)
// on a small instance, so the anytime loop stops before its round limit, and
// the plan is the cheapest of the search's graph: here the lower bound.
TEST(LacamAnytime, StarExhaustsSmallInstance) {
  auto grid = testing::inline_map("....\n.@..\n....");
  const Instance instance = make_instance(grid, ModelParams{},
                                          {testing::at(*grid, 0, 0, 0), testing::at(*grid, 3, 2, 4)},
                                          {testing::at(*grid, 3, 0, 0), testing::at(*grid, 0, 2, 4)});
  const Result r = lacam::solve(instance, anytime_options(1, AnytimeMode::kStar, 1000000));
  expect_valid(instance, r);
  EXPECT_LT(stat(r, "anytime_rounds"), 1000000);
  EXPECT_LE(soc(instance, r), stat(r, "first_solution_soc"));
}

// The refinement's weighted A* (AStarLimits::weight): agents planned one by
// one against the same table (prioritized planning), each weighted path is
// free in the table, ends at the goal no earlier than its hold time, is no
// shorter than the optimal one and respects max_cost; in all the weighted
// searches expand fewer nodes.
TEST(LacamAnytime, WeightedSpaceTimeAStar) {
  const Instance instance = generated("random-32-32-20", 40, 3);
  DistanceTables tables(instance);
  ReservationTable table(*instance.model);
  std::int64_t plain_expansions = 0, weighted_expansions = 0;
  int found = 0;
  for (int a = 0; a < instance.num_agents(); ++a) {
    SCOPED_TRACE(a);
    const AStarResult plain = space_time_astar(*instance.model, tables.agent(a), table, a,
                                               instance.starts[a], Deadline());
    if (plain.status != AStarStatus::kFound) continue;
    const int optimum = static_cast<int>(plain.path.size()) - 1;
    const AStarLimits limits{optimum + 10, 0, 3.0};
    const AStarResult w = space_time_astar(*instance.model, tables.agent(a), table, a,
                                           instance.starts[a], Deadline(), limits);
    ASSERT_EQ(w.status, AStarStatus::kFound);
    const int cost = static_cast<int>(w.path.size()) - 1;
    EXPECT_GE(cost, optimum);
    EXPECT_LE(cost, optimum + 10);
    EXPECT_GE(cost, table.earliest_hold_time(a, instance.goals[a].cell));
    EXPECT_EQ(w.path.front(), instance.starts[a]);
    EXPECT_EQ(w.path.back(), instance.goals[a]);
    EXPECT_TRUE(table.path_fits(a, w.path));
    // Below the optimum there is no path, weighted or not.
    const AStarResult none = space_time_astar(*instance.model, tables.agent(a), table, a,
                                              instance.starts[a], Deadline(),
                                              AStarLimits{optimum - 1, 0, 3.0});
    EXPECT_NE(none.status, AStarStatus::kFound);
    // With wait jumps (SIPP-like rests on the hold-time plateau) the path is
    // as valid: every step free, the goal held from its hold time on.
    const AStarResult j = space_time_astar(*instance.model, tables.agent(a), table, a,
                                           instance.starts[a], Deadline(),
                                           AStarLimits{optimum + 10, 0, 3.0, true});
    ASSERT_EQ(j.status, AStarStatus::kFound);
    EXPECT_GE(static_cast<int>(j.path.size()) - 1, table.earliest_hold_time(a, instance.goals[a].cell));
    EXPECT_EQ(j.path.back(), instance.goals[a]);
    EXPECT_TRUE(table.path_fits(a, j.path));
    plain_expansions += plain.expansions;
    weighted_expansions += w.expansions;
    ++found;
    table.reserve_path(a, w.path);
  }
  EXPECT_GT(found, instance.num_agents() / 2);
  EXPECT_LT(weighted_expansions, plain_expansions);
}

// Wait jumps: another agent crosses the goal late (it waits 40 steps at its
// start first); with jumps the path is as valid (legal steps, all free, goal
// held from its hold time) and no longer than without. (It is not cheaper
// here: 7,092 against 6,978 expansions when written.)
TEST(LacamAnytime, WaitJumpOnTheHoldTimePlateau) {
  const auto grid = testing::inline_map("........\n........\n........");
  const Instance instance = make_instance(grid, ModelParams{},
                                          {testing::at(*grid, 3, 0, 0), testing::at(*grid, 0, 1, 0)},
                                          {testing::at(*grid, 4, 1, 0), testing::at(*grid, 7, 1, 0)});
  DistanceTables tables(instance);
  ReservationTable table(*instance.model);
  const AStarResult other = space_time_astar(*instance.model, tables.agent(1), table, 1,
                                             instance.starts[1], Deadline());
  ASSERT_EQ(other.status, AStarStatus::kFound);
  Path late(40, instance.starts[1]);
  late.insert(late.end(), other.path.begin(), other.path.end());
  table.reserve_path(1, late);
  const int hold = table.earliest_hold_time(0, instance.goals[0].cell);
  ASSERT_GT(hold, 40);
  const AStarResult steps = space_time_astar(*instance.model, tables.agent(0), table, 0,
                                             instance.starts[0], Deadline(),
                                             AStarLimits{-1, 0, 3.0, false});
  const AStarResult jumps = space_time_astar(*instance.model, tables.agent(0), table, 0,
                                             instance.starts[0], Deadline(),
                                             AStarLimits{-1, 0, 3.0, true});
  ASSERT_EQ(steps.status, AStarStatus::kFound);
  ASSERT_EQ(jumps.status, AStarStatus::kFound);
  EXPECT_LE(jumps.path.size(), steps.path.size());
  EXPECT_GE(static_cast<int>(jumps.path.size()) - 1, hold);
  EXPECT_EQ(jumps.path.back(), instance.goals[0]);
  for (std::size_t t = 0; t + 1 < jumps.path.size(); ++t) {
    bool legal = false;
    instance.model->for_each_successor(jumps.path[t], [&](const AgentState& next) {
      legal = legal || next == jumps.path[t + 1];
    });
    EXPECT_TRUE(legal) << "step " << t;
    EXPECT_TRUE(table.is_step_free(0, static_cast<int>(t), jumps.path[t], jumps.path[t + 1]));
  }
}

// Bounded by the clock, LaCAM* runs in only part of the rounds (star_share);
// bounded by rounds, in every one.
TEST(LacamAnytime, StarShareBoundsLacamStarByTime) {
  // 40 agents: a first plan well within the limit under ThreadSanitizer too.
  const Instance instance = generated("random-32-32-20", 40, 2);
  SolveOptions timed = anytime_options(9, AnytimeMode::kBoth, 0);
  timed.deadline = Deadline(1500);
  timed.params.lacam.portfolio = false;  // a first plan of LNS2's gets no LaCAM* rounds
  const Result r = lacam::solve(instance, timed);
  expect_valid(instance, r);
  EXPECT_GE(stat(r, "star_rounds"), 1);
  EXPECT_LT(stat(r, "star_rounds"), stat(r, "anytime_rounds"));
  const Result bounded = lacam::solve(instance, anytime_options(9, AnytimeMode::kBoth, 40));
  expect_valid(instance, bounded);
  EXPECT_EQ(stat(bounded, "star_rounds"), 40);
}

TEST(LacamAnytime, EdgeLossCountsAgentsNotResting) {
  const Config goals = {AgentState{1, 0, 0}, AgentState{2, 0, 0}};
  const Config from = {AgentState{1, 0, 0}, AgentState{3, 0, 0}};
  // Agent 0 rests at its goal, agent 1 arrives in the second step.
  const std::vector<Config> edge = {{AgentState{1, 0, 0}, AgentState{3, 0, 0}},
                                    {AgentState{1, 0, 0}, AgentState{2, 0, 0}},
                                    {AgentState{1, 0, 0}, AgentState{2, 0, 0}}};
  EXPECT_EQ(lacam::edge_loss(from, edge, goals), 2);
}

TEST(LacamAnytime, CommandLineFlags) {
  using testing::run_cli;
  testing::TempDir dir;
  const std::string map = testing::maps_dir() + "/random-32-32-20.map";
  const std::string scen = dir.path("a.scen"), result = dir.path("r.txt");
  ASSERT_EQ(run_cli({"gen", "-m", map, "-N", "40", "--seed", "2", "-o", scen}).code, 0);
  const auto solve = run_cli({"solve", "-m", map, "-i", scen, "-N", "40", "--anytime",
                              "--anytime-mode", "refine", "-t", "3", "--threads", "2", "-o", result});
  ASSERT_EQ(solve.code, 0) << solve.err;
  EXPECT_EQ(run_cli({"validate", "-m", map, result, "-i", scen}).code, 0);
  std::ifstream in(result);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("soc_over_time="), std::string::npos);
  EXPECT_NE(text.find("first_solution_ms="), std::string::npos);
  EXPECT_NE(text.find("portfolio=lacam+lns2"), std::string::npos);  // with two threads
  const auto one_thread = run_cli({"solve", "-m", map, "-i", scen, "-N", "40", "--anytime",
                                   "--anytime-portfolio", "0", "--refine-parallel", "0", "-t",
                                   "3", "-o", result});
  ASSERT_EQ(one_thread.code, 0) << one_thread.err;
  std::ifstream in2(result);
  const std::string text2((std::istreambuf_iterator<char>(in2)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text2.find("portfolio="), std::string::npos);
  EXPECT_EQ(text2.find("refine2_iterations="), std::string::npos);
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--anytime-mode", "star"},           // without --anytime
        std::vector<std::string>{"--anytime", "--anytime-mode", "x"},  // unknown mode
        std::vector<std::string>{"--anytime", "--solver", "pp"},       // lacam only
        std::vector<std::string>{"--anytime-portfolio", "0"},          // without --anytime
        std::vector<std::string>{"--refine-parallel", "0"},            // without --anytime
        std::vector<std::string>{"--anytime", "--refine-anneal", "-1"}}) {  // negative
    std::vector<std::string> args = {"solve", "-m", map, "-i", scen, "-N", "40", "-o", result};
    args.insert(args.end(), bad.begin(), bad.end());
    EXPECT_EQ(run_cli(args).code, 2);
  }
}

}  // namespace
}  // namespace mawpf
