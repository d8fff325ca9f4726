// Lifelong MAWPF (SPEC 8): the assignment rule on hand-made plans (through
// the oracle), the planner on a benchmark map (validated, deterministic),
// and the command line end to end.
#include "mawpf/solvers/lifelong.hpp"

#include <gtest/gtest.h>

#include "mawpf/io/result_io.hpp"
#include "mawpf/io/scenario.hpp"
#include "mawpf/io/tasks.hpp"
#include "mawpf/validate/lifelong_validator.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

using testing::at;

ModelParams model(int vmax, int trot) {
  ModelParams p;
  p.vmax = vmax;
  p.trot = trot;
  return p;
}

// A 6x1 corridor, Vmax = 1, Trot = 1 (heading 0 = east).
struct Corridor {
  std::shared_ptr<const Grid> grid = testing::inline_map("......");
  int c(int x) const { return grid->cell(x, 0); }
  AgentState s(int x, int v = 0) const { return at(*grid, x, 0, 0, v); }
  LifelongReport check(const std::vector<Config>& plan, const std::vector<int>& xs) const {
    std::vector<int> cells;
    for (int x : xs) cells.push_back(c(x));
    const Instance instance = make_instance(grid, model(1, 1), plan[0], plan[0]);
    return validate_lifelong_plan(instance, plan, cells);
  }
};

// Accelerate at (0,0), pass (1,0) at speed 1, stop on (2,0), stay.
std::vector<Config> drive_to_2(const Corridor& k) {
  return {{k.s(0)}, {k.s(0, 1)}, {k.s(1, 1)}, {k.s(2)}, {k.s(2)}};
}

TEST(LifelongRule, FinishesOnlyAtRest) {
  Corridor k;
  const LifelongReport passing = k.check(drive_to_2(k), {1, 3});
  ASSERT_TRUE(passing.valid()) << passing.violation->message;
  EXPECT_EQ(passing.tasks_finished, 0);  // (1,0) was crossed at v = 1
  const LifelongReport stopping = k.check(drive_to_2(k), {2, 5});
  EXPECT_EQ(stopping.tasks_finished, 1);
  EXPECT_EQ(stopping.finish_times, (std::vector<int>{3}));
}

TEST(LifelongRule, NoFinishAtTheStepTheTaskWasGiven) {
  Corridor k;
  // At rest on its task cell at t = 0, but moving at t = 1: never finished.
  EXPECT_EQ(k.check(drive_to_2(k), {0, 5}).tasks_finished, 0);
  // Still at rest there at t = 1: finished at t = 1, not 0.
  const LifelongReport stay = k.check({{k.s(0)}, {k.s(0)}}, {0, 5});
  EXPECT_EQ(stay.finish_times, (std::vector<int>{1}));
}

TEST(LifelongRule, AgentsFinishingTogetherTakeTasksInIndexOrder) {
  Corridor k;
  const Config q = {k.s(0), k.s(5)};
  // Both finish at t = 1; agent 0 then gets (3,0), agent 1 (5,0), which it
  // stands on: it finishes again at t = 2, and the file has run out.
  const LifelongReport r = k.check({q, q, q, q}, {0, 5, 3, 5});
  ASSERT_TRUE(r.valid());
  EXPECT_EQ(r.tasks_finished, 3);
  EXPECT_EQ(r.finished_per_agent, (std::vector<int>{1, 2}));
  EXPECT_EQ(r.finish_times, (std::vector<int>{1, 1, 2}));
}

TEST(LifelongRule, FileRunningOutLeavesAgentsIdle) {
  Corridor k;
  const Config q = {k.s(0), k.s(5)};
  const LifelongReport r = k.check({q, q, q, q}, {0});
  EXPECT_EQ(r.tasks_finished, 1);
  EXPECT_EQ(r.finished_per_agent, (std::vector<int>{1, 0}));
}

TEST(LifelongRule, IllegalStepsAreViolations) {
  Corridor k;
  const LifelongReport r = k.check({{k.s(0)}, {k.s(2)}}, {2});
  ASSERT_FALSE(r.valid());
  EXPECT_EQ(r.tasks_finished, 0);
}

std::vector<int> tasks_for(const Grid& grid, int count, std::uint64_t seed) {
  return generate_tasks(grid, count, seed);
}

TEST(LifelongPlanner, ValidatedDeterministicAndTheSameWithOrWithoutBuildAhead) {
  auto grid = testing::shared_map("random-32-32-20");
  const Instance instance = generate_instance(grid, 40, model(2, 2), 3);
  // 70 tasks for 40 agents: the file runs out during the run.
  const std::vector<int> tasks = tasks_for(*grid, 70, 5);
  lifelong::LifelongParams params;
  params.steps = 150;
  params.step_time_ms = 1e9;  // never binds, so the plan depends on the seed only
  const lifelong::LifelongResult a = lifelong::run(instance, tasks, params, 11);
  ASSERT_TRUE(a.completed);
  ASSERT_EQ(a.plan.size(), 151u);
  const LifelongReport report = validate_lifelong_plan(instance, a.plan, tasks);
  ASSERT_TRUE(report.valid()) << report.violation->message;
  EXPECT_EQ(report.tasks_finished, a.tasks_finished);
  EXPECT_EQ(report.finished_per_agent, a.finished_per_agent);
  EXPECT_GT(a.tasks_finished, 40);
  params.prefetch = 0;
  const lifelong::LifelongResult b = lifelong::run(instance, tasks, params, 11);
  EXPECT_EQ(b.plan, a.plan);
}

TEST(LifelongPlanner, FollowerAllowAndVmax1Trot1AreValid) {
  auto grid = testing::shared_map("warehouse-10-20-10-2-1");
  for (const ModelParams base : {model(1, 1), model(2, 1)}) {
    ModelParams p = base;
    p.follower = FollowerMode::kAllow;
    const Instance instance = generate_instance(grid, 60, p, 2);
    const std::vector<int> tasks = tasks_for(*grid, 1000, 2);
    lifelong::LifelongParams params;
    params.steps = 100;
    const lifelong::LifelongResult r = lifelong::run(instance, tasks, params, 1);
    ASSERT_TRUE(r.completed);
    const LifelongReport report = validate_lifelong_plan(instance, r.plan, tasks);
    ASSERT_TRUE(report.valid()) << report.violation->message;
    EXPECT_EQ(report.tasks_finished, r.tasks_finished);
    EXPECT_GT(r.tasks_finished, 0);
  }
}

TEST(LifelongPlanner, ABudgetThatBindsFallsBackAndStaysValid) {
  auto grid = testing::shared_map("random-32-32-20");
  const Instance instance = generate_instance(grid, 80, model(2, 2), 4);
  const std::vector<int> tasks = tasks_for(*grid, 2000, 4);
  lifelong::LifelongParams params;
  params.steps = 120;
  params.step_time_ms = 1e-3;  // expires at the generator's first deadline check
  const lifelong::LifelongResult r = lifelong::run(instance, tasks, params, 2);
  ASSERT_TRUE(r.completed);
  EXPECT_GT(r.fallback_steps + r.stop_steps, 0);
  const LifelongReport report = validate_lifelong_plan(instance, r.plan, tasks);
  ASSERT_TRUE(report.valid()) << report.violation->message;
  EXPECT_EQ(report.tasks_finished, r.tasks_finished);
}

class LifelongCli : public ::testing::Test {
 protected:
  testing::TempDir dir;
  std::string map = testing::maps_dir() + "/random-32-32-20.map";
  std::string scen = dir.path("a.scen");
  std::string tasks = dir.path("t.tasks");
  std::string result = dir.path("r.txt");
  void SetUp() override {
    ASSERT_EQ(testing::run_cli({"gen", "-m", map, "-N", "20", "--seed", "1", "-o", scen}).code, 0);
    ASSERT_EQ(testing::run_cli({"gen-tasks", "-m", map, "--count", "300", "--seed", "1", "-o", tasks}).code, 0);
  }
  std::string tamper(const std::string& key, const std::string& value) {
    std::string text = read_file_text(result);
    const auto pos = text.find("\n" + key + "=") + 1;
    text.replace(pos, text.find('\n', pos) - pos, key + "=" + value);
    return dir.file("tampered.txt", text);
  }
};

TEST_F(LifelongCli, RunWritesAResultThatValidates) {
  const auto run = testing::run_cli(
      {"lifelong", "-m", map, "-i", scen, "-N", "20", "--tasks", tasks, "--steps", "60", "-o", result});
  ASSERT_EQ(run.code, 0) << run.err;
  const ResultFile r = load_result(result, load_map(map));
  EXPECT_TRUE(r.lifelong);
  EXPECT_TRUE(r.solved);
  EXPECT_EQ(r.plan.size(), 61u);
  EXPECT_EQ(r.keys.count("goals"), 0u);
  EXPECT_EQ(r.keys.count("soc"), 0u);
  const auto check = testing::run_cli({"validate", "-m", map, result, "-i", scen, "--tasks", tasks});
  EXPECT_EQ(check.code, 0) << check.out << check.err;
  EXPECT_NE(check.out.find("tasks_finished=" + r.keys.at("tasks_finished")), std::string::npos) << check.out;
  const long long k = std::stoll(r.keys.at("tasks_finished"));
  const auto wrong = testing::run_cli({"validate", "-m", map, tamper("tasks_finished", std::to_string(k + 1)),
                                       "-i", scen, "--tasks", tasks});
  EXPECT_EQ(wrong.code, 1);
  EXPECT_NE(wrong.out.find("wrong-tasks_finished"), std::string::npos) << wrong.out;
  const auto bad_tp =
      testing::run_cli({"validate", "-m", map, tamper("throughput", "9.5"), "-i", scen, "--tasks", tasks});
  EXPECT_EQ(bad_tp.code, 1);
  EXPECT_NE(bad_tp.out.find("wrong-throughput"), std::string::npos) << bad_tp.out;
  const auto no_tasks = testing::run_cli({"validate", "-m", map, result, "-i", scen});
  EXPECT_EQ(no_tasks.code, 2);
  // The other readers of result files take lifelong results too.
  const auto json = testing::run_cli({"export", "--format", "json", "-m", map, result});
  EXPECT_EQ(json.code, 0) << json.err;
  EXPECT_NE(json.out.find("\"goal\":null"), std::string::npos);
  const auto view = testing::run_cli({"view", "-m", map, result, "--tasks", tasks, "-o", dir.path("v.html")});
  EXPECT_EQ(view.code, 0) << view.err;
  EXPECT_NE(view.out.find("valid"), std::string::npos) << view.out;
}

TEST_F(LifelongCli, BadTaskFileIsExitTwoWithFileAndLine) {
  const std::string bad = dir.file("bad.tasks", "tasks 1\n1 1\n# fine\n99 0\n");
  const auto run = testing::run_cli(
      {"lifelong", "-m", map, "-i", scen, "-N", "20", "--tasks", bad, "--steps", "10", "-o", result});
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find(bad + ":4: task (99,0) is outside the map"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1);
  const auto zero = testing::run_cli({"gen-tasks", "-m", map, "--count", "0", "-o", dir.path("z.tasks")});
  EXPECT_EQ(zero.code, 2);
}

}  // namespace
}  // namespace mawpf
