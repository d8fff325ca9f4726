#include "mawpf/solvers/pp.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <numeric>
#include <string>

#include "mawpf/search/distance_table.hpp"
#include "mawpf/model/grid.hpp"
#include "mawpf/model/instance.hpp"
#include "mawpf/io/scenario.hpp"
#include "mawpf/validate/validator.hpp"

namespace mawpf {
namespace {

// Rows separated by '\n'; the MovingAI header is added here.
std::shared_ptr<const Grid> rows_map(const std::string& rows) {
  int height = 0;
  std::size_t width = 0;
  for (std::size_t begin = 0; begin < rows.size(); ++height) {
    std::size_t end = rows.find('\n', begin);
    if (end == std::string::npos) end = rows.size();
    width = end - begin;
    begin = end + 1;
  }
  const std::string text = "type octile\nheight " + std::to_string(height) + "\nwidth " +
                           std::to_string(width) + "\nmap\n" + rows + "\n";
  return std::make_shared<const Grid>(parse_map(text, "inline.map"));
}

std::shared_ptr<const Grid> shared_map(const std::string& name) {
  return std::make_shared<const Grid>(load_map(std::string(MAWPF_MAPS_DIR) + "/" + name + ".map"));
}

// State at (x, y) facing `degrees` at rest, for the default Trot = 2.
AgentState at(const Grid& grid, int x, int y, int degrees) {
  return AgentState{grid.cell(x, y), static_cast<std::uint8_t>(degrees / 45), 0};
}

ModelParams model(FollowerMode mode = FollowerMode::kForbid) {
  ModelParams p;
  p.follower = mode;
  return p;
}

SolveOptions options(bool restarts, double limit_ms = 30000, std::uint64_t seed = 0) {
  SolveOptions o;
  o.deadline = Deadline(limit_ms);
  o.seed = seed;
  o.params.pp.restarts = restarts;
  return o;
}

long long soc(const Instance& instance, const Result& result) {
  const std::vector<int> costs = agent_costs(result.plan, instance.goals);
  return std::accumulate(costs.begin(), costs.end(), 0LL);
}

long long lower_bound(const Instance& instance) {
  DistanceTables tables(instance);
  return tables.lower_bound();
}

// A solved result must be a valid plan, with SoC at least the lower bound.
void expect_valid_solution(const Instance& instance, const Result& result) {
  ASSERT_EQ(result.status, SolveStatus::kSolved);
  const ValidationReport report = validate_plan(instance, result.plan);
  ASSERT_TRUE(report.valid()) << report.violation->message;
  EXPECT_EQ(report.soc, soc(instance, result));
  EXPECT_GE(soc(instance, result), lower_bound(instance));
}

TEST(Pp, SingleAgentCostIsItsDistance) {
  const auto grid = rows_map("......\n.@@...\n...@..\n......");
  const Instance instance = make_instance(grid, model(), {at(*grid, 0, 0, 0)}, {at(*grid, 5, 3, 90)});
  const Result result = pp::solve(instance, options(false));
  expect_valid_solution(instance, result);
  EXPECT_EQ(soc(instance, result), lower_bound(instance));
  EXPECT_EQ(static_cast<long long>(result.plan.size()) - 1, lower_bound(instance));
}

TEST(Pp, AgentAlreadyAtItsGoalGivesAOneConfigurationPlan) {
  const auto grid = rows_map("...");
  const Instance instance = make_instance(grid, model(), {at(*grid, 1, 0, 0)}, {at(*grid, 1, 0, 0)});
  const Result result = pp::solve(instance, options(false));
  expect_valid_solution(instance, result);
  EXPECT_EQ(result.plan.size(), 1u);
}

TEST(Pp, TwoAgentsCrossing) {
  const auto grid = rows_map(".....\n.....\n.....\n.....\n.....");
  for (FollowerMode mode : {FollowerMode::kForbid, FollowerMode::kAllow}) {
    const Instance instance =
        make_instance(grid, model(mode), {at(*grid, 0, 2, 0), at(*grid, 2, 0, 270)},
                      {at(*grid, 4, 2, 0), at(*grid, 2, 4, 270)});
    const Result result = pp::solve(instance, options(false));
    expect_valid_solution(instance, result);
  }
}

TEST(Pp, LowPriorityAgentWaitsInAPocket) {
  // Agent 1 leaves the pocket (3, 1) for the west end while agent 0 crosses the
  // corridor eastwards: one of them has to let the other pass first.
  const auto grid = rows_map(".......\n@@@.@@@");
  const Instance instance = make_instance(grid, model(), {at(*grid, 0, 0, 0), at(*grid, 3, 1, 90)},
                                          {at(*grid, 6, 0, 0), at(*grid, 0, 0, 180)});
  const Result result = pp::solve(instance, options(true, 5000));
  expect_valid_solution(instance, result);
}

// Agent 0 reaches its goal (4, 0) on the corridor at t = 2 and turns there to
// face south: c*_0 = 6. Agent 1 must pass (4, 0) going east, c*_1 = 4. The
// default order (0 first) holds the corridor before agent 1 can pass it.
Instance goal_on_corridor(FollowerMode mode) {
  const auto grid = rows_map(".......\n@@@@.@@");
  return make_instance(grid, model(mode), {at(*grid, 4, 1, 90), at(*grid, 2, 0, 0)},
                       {at(*grid, 4, 0, 270), at(*grid, 6, 0, 0)});
}

TEST(Pp, GoalHoldOnACorridorFailsCleanlyInTheDefaultOrder) {
  for (FollowerMode mode : {FollowerMode::kForbid, FollowerMode::kAllow}) {
    const Instance instance = goal_on_corridor(mode);
    DistanceTables tables(instance);
    ASSERT_GT(tables.start_distances()[0], tables.start_distances()[1]);  // agent 0 goes first
    const Result result = pp::solve(instance, options(false));
    EXPECT_EQ(result.status, SolveStatus::kFailed);
    EXPECT_TRUE(result.plan.empty());
  }
}

TEST(Pp, GoalHoldOnACorridorIsSolvedWithRestarts) {
  for (FollowerMode mode : {FollowerMode::kForbid, FollowerMode::kAllow}) {
    const Instance instance = goal_on_corridor(mode);
    const Result result = pp::solve(instance, options(true, 5000, 3));
    expect_valid_solution(instance, result);
    ASSERT_NE(result.stats.find("pp_restarts"), nullptr);
    EXPECT_NE(*result.stats.find("pp_restarts"), "0");
  }
}

TEST(Pp, RestartsAreDeterministicForASeed) {
  const Instance corridor = goal_on_corridor(FollowerMode::kForbid);
  const Instance generated =
      generate_instance(shared_map("room-32-32-4"), 30, model(), /*seed=*/11);
  for (const Instance* instance : {&corridor, &generated}) {
    const Result a = pp::solve(*instance, options(true, 30000, 42));
    const Result b = pp::solve(*instance, options(true, 30000, 42));
    expect_valid_solution(*instance, a);
    EXPECT_EQ(a.plan, b.plan);
    EXPECT_EQ(*a.stats.find("pp_restarts"), *b.stats.find("pp_restarts"));
  }
}

TEST(Pp, UnreachableGoalIsUnsolvable) {
  const auto grid = rows_map("..@..");
  const Instance instance = make_instance(grid, model(), {at(*grid, 0, 0, 0)}, {at(*grid, 4, 0, 0)});
  EXPECT_EQ(pp::solve(instance, options(true, 1000)).status, SolveStatus::kUnsolvable);
}

TEST(Pp, HonoursTheDeadlineOnABigInstance) {
  const Instance instance =
      generate_instance(shared_map("warehouse-10-20-10-2-1"), 300, model(), /*seed=*/5);
  const auto begin = std::chrono::steady_clock::now();
  const Result result = pp::solve(instance, options(true, 50));
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count();
  EXPECT_LT(ms, 1000.0);
  if (result.status == SolveStatus::kSolved) {
    expect_valid_solution(instance, result);
  } else {
    EXPECT_EQ(result.status, SolveStatus::kTimeout);
    EXPECT_TRUE(result.plan.empty());
  }
}

struct SharedCase {
  std::string map;
  int agents;
  FollowerMode mode;
};

class PpSharedMap : public ::testing::TestWithParam<SharedCase> {};

// The required test: generated instances on the shared maps are solved, the
// plans are valid and SoC >= LB. Restarts keep it robust against an unlucky
// default order (PP is incomplete).
TEST_P(PpSharedMap, SolvesGeneratedInstancesValidly) {
  const SharedCase& c = GetParam();
  for (std::uint64_t seed : {1, 2}) {
    const Instance instance = generate_instance(shared_map(c.map), c.agents, model(c.mode), seed);
    const Result result = pp::solve(instance, options(true, 30000, seed));
    SCOPED_TRACE(c.map + " seed " + std::to_string(seed));
    expect_valid_solution(instance, result);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Pp, PpSharedMap,
    ::testing::Values(SharedCase{"random-32-32-20", 25, FollowerMode::kForbid},
                      SharedCase{"room-32-32-4", 25, FollowerMode::kForbid},
                      SharedCase{"maze-32-32-4", 20, FollowerMode::kForbid},
                      SharedCase{"warehouse-10-20-10-2-1", 30, FollowerMode::kForbid},
                      SharedCase{"random-32-32-20", 25, FollowerMode::kAllow},
                      SharedCase{"warehouse-10-20-10-2-1", 30, FollowerMode::kAllow}),
    [](const ::testing::TestParamInfo<SharedCase>& info) {
      std::string name = info.param.map + "_" + to_string(info.param.mode);
      for (char& ch : name) {
        if (ch == '-') ch = '_';
      }
      return name;
    });

}  // namespace
}  // namespace mawpf
