#include <gtest/gtest.h>

#include "mawpf/io/scenario.hpp"
#include "mawpf/solvers/lacam.hpp"
#include "mawpf/validate/validator.hpp"
#include "solvers/lacam/endgame.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

using testing::at;
using testing::inline_map;
using testing::shared_map;
using testing::stat;

constexpr int kEast = 0, kNorth = 6;  // heading indices at Trot = 2

// A one-cell-wide corridor with one-cell pockets below x = 3 and x = 6.
// Agent 0 must drive from the west end to the east end through the goal
// cells of agents 1 and 2, which rest at (3, 0) and (6, 0): each has to move
// into its pocket and come out again.
Instance corridor_through_goals() {
  auto grid = inline_map("........\n@@@.@@.@");
  return make_instance(grid, ModelParams{},
                       {at(*grid, 0, 0, kEast), at(*grid, 3, 0, kNorth), at(*grid, 6, 0, kNorth)},
                       {at(*grid, 7, 0, kEast), at(*grid, 3, 0, kNorth), at(*grid, 6, 0, kNorth)});
}

SolveOptions endgame_options(std::uint64_t seed) {
  SolveOptions o = testing::solve_options(seed, 30000);
  o.params.lacam.endgame = true;
  return o;
}

// From a configuration with agents resting on another agent's way, the
// endgame's steps lead every agent to its goal, collision-free (the
// validator, from that configuration as the start).
TEST(Endgame, StepsFromAConfigurationReachTheGoalsAndAreValid) {
  const Instance instance = corridor_through_goals();
  const SolveOptions options = endgame_options(1);
  lacam::Endgame endgame(instance, options);
  const Deadline deadline(30000);
  const std::vector<Config> steps = endgame.plan(instance.starts, 0, deadline);
  ASSERT_GE(steps.size(), 2u);
  EXPECT_EQ(steps.front(), instance.starts);
  EXPECT_EQ(steps.back(), instance.goals);
  const ValidationReport report = validate_plan(instance, steps);
  EXPECT_TRUE(report.valid()) << report.violation->message;
  EXPECT_EQ(endgame.stats().solved_agents, 3);
  EXPECT_GE(endgame.stats().attempts, 1);
}

// The agents away from their goals in a generated instance: a dozen agents
// of random-32-32-20 moved off their goals (to their start cells, which no
// goal occupies), every other agent at its goal. Every part is solved and the
// steps are valid from that configuration.
TEST(Endgame, SolvesEveryPartOfARealMap) {
  Instance instance = generate_instance(shared_map("random-32-32-20"), 120, ModelParams{}, 4);
  Config q = instance.goals;
  std::vector<std::uint8_t> goal_cell(static_cast<std::size_t>(instance.grid->num_cells()), 0);
  for (const AgentState& g : instance.goals) goal_cell[g.cell] = 1;
  int moved = 0;
  for (int i = 0; i < instance.num_agents() && moved < 12; ++i) {
    if (goal_cell[instance.starts[i].cell]) continue;
    q[i] = instance.starts[i];
    ++moved;
  }
  ASSERT_EQ(moved, 12);
  instance.starts = q;
  const SolveOptions options = endgame_options(2);
  lacam::Endgame endgame(instance, options);
  const std::vector<Config> steps = endgame.plan(q, 0, Deadline(30000));
  ASSERT_GE(steps.size(), 2u);
  EXPECT_EQ(steps.back(), instance.goals);
  const ValidationReport report = validate_plan(instance, steps);
  EXPECT_TRUE(report.valid()) << report.violation->message;
}

// A part with more agents than endgame_max_neighbourhood is not tried, and
// then nothing is returned (all parts or nothing).
TEST(Endgame, ReturnsNothingWhenAPartIsTooLarge) {
  const Instance instance = corridor_through_goals();
  SolveOptions options = endgame_options(1);
  options.params.lacam.endgame_max_neighbourhood = 2;
  lacam::Endgame endgame(instance, options);
  EXPECT_TRUE(endgame.plan(instance.starts, 0, Deadline(30000)).empty());
  EXPECT_EQ(endgame.stats().attempts, 0);
}

// Inside LaCAM: with an attempt at the first check, the endgame's node is
// the goal; the plan is valid and the same seed gives the same plan.
TEST(Endgame, LacamSplicesTheEndgameDeterministically) {
  Instance instance = generate_instance(shared_map("random-32-32-20"), 40, ModelParams{}, 6);
  SolveOptions options = endgame_options(3);
  options.params.lacam.endgame_patience = 1;
  options.params.lacam.endgame_max_agents = 40;
  const Result a = lacam::solve(instance, options);
  testing::expect_solved_and_valid(instance, a);
  EXPECT_GT(stat(a, "endgame_agents"), 0);
  const Result b = lacam::solve(instance, options);
  EXPECT_EQ(a.plan, b.plan);
}

// The share of the fleet stands in for endgame_max_agents when it is more:
// 1.0 of 40 agents is the same limit as endgame_max_agents = 40.
TEST(Endgame, AShareOfTheFleetRaisesTheAgentLimit) {
  Instance instance = generate_instance(shared_map("random-32-32-20"), 40, ModelParams{}, 6);
  SolveOptions by_count = endgame_options(3);
  by_count.params.lacam.endgame_patience = 1;
  by_count.params.lacam.endgame_max_agents = 40;
  by_count.params.lacam.endgame_max_agents_share = 0;
  SolveOptions by_share = by_count;
  by_share.params.lacam.endgame_max_agents = 1;
  by_share.params.lacam.endgame_max_agents_share = 1.0;
  const Result a = lacam::solve(instance, by_count);
  const Result b = lacam::solve(instance, by_share);
  testing::expect_solved_and_valid(instance, b);
  EXPECT_GT(stat(b, "endgame_agents"), 0);
  EXPECT_EQ(a.plan, b.plan);
  EXPECT_EQ(stat(a, "endgame_attempts"), stat(b, "endgame_attempts"));
}

// Off: no endgame statistics, and the plan is LaCAM's alone.
TEST(Endgame, OffLeavesLacamAlone) {
  Instance instance = generate_instance(shared_map("random-32-32-20"), 40, ModelParams{}, 6);
  SolveOptions options = endgame_options(3);
  options.params.lacam.endgame = false;
  const Result r = lacam::solve(instance, options);
  testing::expect_solved_and_valid(instance, r);
  EXPECT_EQ(r.stats.find("endgame_attempts"), nullptr);
}

}  // namespace
}  // namespace mawpf
