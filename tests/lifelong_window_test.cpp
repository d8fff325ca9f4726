// The lifelong planner's windowed LaCAM option and the per-step cap on PIBT
// inheritance calls (issue 14): every plan replayed by the lifelong
// validator, same seed same plan.
#include <gtest/gtest.h>

#include "mawpf/io/result_io.hpp"
#include "mawpf/io/scenario.hpp"
#include "mawpf/io/tasks.hpp"
#include "mawpf/solvers/lifelong.hpp"
#include "mawpf/validate/lifelong_validator.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

ModelParams model(int vmax, int trot) {
  ModelParams p;
  p.vmax = vmax;
  p.trot = trot;
  return p;
}

void expect_valid(const Instance& instance, const lifelong::LifelongResult& r, const std::vector<int>& tasks) {
  ASSERT_TRUE(r.completed);
  const LifelongReport report = validate_lifelong_plan(instance, r.plan, tasks);
  ASSERT_TRUE(report.valid()) << report.violation->message;
  EXPECT_EQ(report.tasks_finished, r.tasks_finished);
  EXPECT_EQ(report.finished_per_agent, r.finished_per_agent);
}

TEST(LifelongWindow, WindowedLacamIsValidAndTheSameForTheSameSeed) {
  auto grid = testing::shared_map("random-32-32-20");
  // 120 agents on 819 cells.
  const Instance instance = generate_instance(grid, 120, model(2, 2), 3);
  const std::vector<int> tasks = generate_tasks(*grid, 2000, 5);
  lifelong::LifelongParams params;
  params.planner = lifelong::LifelongPlanner::kLacam;
  params.steps = 80;
  params.window = 3;
  params.window_nodes = 12;
  params.step_time_ms = 1e9;  // never binds, so the plan depends on the seed only
  const lifelong::LifelongResult a = lifelong::run(instance, tasks, params, 7);
  expect_valid(instance, a, tasks);
  EXPECT_EQ(a.window_searches, 80);
  EXPECT_GE(a.window_calls, a.window_searches * params.window);  // a goal takes W calls at least
  EXPECT_LE(a.window_goals, a.window_searches);
  EXPECT_GT(a.tasks_finished, 0);
  const lifelong::LifelongResult b = lifelong::run(instance, tasks, params, 7);
  EXPECT_EQ(b.plan, a.plan);
  // Two steps committed per search: half the searches, still valid.
  params.commit = 2;
  const lifelong::LifelongResult c = lifelong::run(instance, tasks, params, 7);
  expect_valid(instance, c, tasks);
  EXPECT_LE(c.window_searches, 41);
  EXPECT_GE(c.window_searches, 40);
}

TEST(LifelongWindow, StepCallCapIsValidDeterministicAndInertWhenItDoesNotBind) {
  auto grid = testing::shared_map("random-32-32-20");
  const Instance instance = generate_instance(grid, 150, model(2, 2), 4);
  const std::vector<int> tasks = generate_tasks(*grid, 2000, 4);
  lifelong::LifelongParams params;
  params.steps = 60;
  params.step_time_ms = 1e9;
  params.step_calls = 0;  // no cap
  const lifelong::LifelongResult free_run = lifelong::run(instance, tasks, params, 3);
  expect_valid(instance, free_run, tasks);
  params.step_calls = 1LL << 40;  // never binds: the same plan as without a cap
  EXPECT_EQ(lifelong::run(instance, tasks, params, 3).plan, free_run.plan);
  params.step_calls = 5;  // binds at every step: fewer inheritance calls, still valid
  const lifelong::LifelongResult capped = lifelong::run(instance, tasks, params, 3);
  expect_valid(instance, capped, tasks);
  EXPECT_LT(capped.pibt_calls, free_run.pibt_calls);
  EXPECT_EQ(lifelong::run(instance, tasks, params, 3).plan, capped.plan);
}

TEST(LifelongWindow, CliTakesThePlannerFlagsStrictly) {
  testing::TempDir dir;
  const std::string map = testing::maps_dir() + "/random-32-32-20.map";
  const std::string scen = dir.path("a.scen"), tasks = dir.path("t.tasks"), result = dir.path("r.txt");
  ASSERT_EQ(testing::run_cli({"gen", "-m", map, "-N", "20", "--seed", "1", "-o", scen}).code, 0);
  ASSERT_EQ(testing::run_cli({"gen-tasks", "-m", map, "--count", "300", "--seed", "1", "-o", tasks}).code, 0);
  const std::vector<std::string> base = {"lifelong", "-m", map, "-i", scen, "-N", "20", "--tasks", tasks,
                                         "--steps", "30", "-o", result};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    return testing::run_cli(args);
  };
  const auto run = with({"--planner", "lacam", "--window", "3", "--commit", "2", "--window-nodes", "8"});
  ASSERT_EQ(run.code, 0) << run.err;
  const ResultFile r = load_result(result, load_map(map));
  EXPECT_EQ(r.keys.at("planner"), "lacam");
  EXPECT_EQ(r.keys.at("window"), "3");
  EXPECT_EQ(testing::run_cli({"validate", "-m", map, result, "-i", scen, "--tasks", tasks}).code, 0);
  EXPECT_EQ(with({"--planner", "lacam3"}).code, 2);
  EXPECT_EQ(with({"--window", "3", "--commit", "4"}).code, 2);
  EXPECT_EQ(with({"--window", "2x"}).code, 2);
  EXPECT_EQ(with({"--step-calls", "-1"}).code, 2);
  EXPECT_EQ(with({"--subtree-budget", "1e3"}).code, 2);
}

}  // namespace
}  // namespace mawpf
