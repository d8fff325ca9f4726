// Timed trajectories (docs/timed-trajectories.md): the frame on a hand-made
// plan, the round trip back to the grid plan on a benchmark map, and the
// `export --format timed-json | timed-csv` commands.
#include "mawpf/io/timed_trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "mawpf/io/scenario.hpp"
#include "mawpf/solvers/registry.hpp"
#include "mawpf/util/error.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

using nlohmann::json;
constexpr double kPi = std::numbers::pi;

const char* kMap = "type octile\nheight 3\nwidth 5\nmap\n.....\n.....\n.....\n";
// Agent 0 drives two cells east (accelerate, cruise, brake); agent 1 turns
// from north to west through 135 degrees, agent 2 from east to south (270).
const char* kResult =
    "agents=3\nmap_file=m.map\nsolver=hand\nsolved=1\nsoc=7\nsoc_lb=7\nmakespan=3\ncomp_time=0\n"
    "vmax=2\ntrot=2\nfollower=forbid\nstatus=solved\n"
    "starts=(0,0,0,0),(4,2,90,0),(0,2,0,0),\ngoals=(2,0,0,0),(4,2,180,0),(0,2,270,0),\nsolution=\n"
    "0:(0,0,0,0),(4,2,90,0),(0,2,0,0),\n1:(0,0,0,1),(4,2,135,0),(0,2,315,0),\n"
    "2:(1,0,0,1),(4,2,180,0),(0,2,270,0),\n3:(2,0,0,0),(4,2,180,0),(0,2,270,0),\n";

class TimedTrajectoryTest : public ::testing::Test {
 protected:
  Grid grid = parse_map(kMap, "m.map");
  ResultFile result = parse_result(kResult, "r.txt", grid);
  TimedFrame frame{0.5, 0.25};
};

TEST_F(TimedTrajectoryTest, WaypointsAreCellCentresInTheRep103Frame) {
  const auto agents = timed_trajectories(result.plan, grid, result.params, frame, "r.txt");
  ASSERT_EQ(agents.size(), 3u);
  ASSERT_EQ(agents[0].size(), 4u);
  // Agent 0, row 0 (the top row) is y = (3 - 0 - 0.5) * 0.5 = 1.25.
  const TimedWaypoint& a = agents[0][1];
  EXPECT_DOUBLE_EQ(a.t, 0.25);
  EXPECT_DOUBLE_EQ(a.x, 0.25);
  EXPECT_DOUBLE_EQ(a.y, 1.25);
  EXPECT_DOUBLE_EQ(a.yaw, 0.0);
  EXPECT_DOUBLE_EQ(a.v, 2.0);  // one cell of 0.5 m in 0.25 s
  EXPECT_DOUBLE_EQ(agents[0][2].x, 0.75);
  EXPECT_DOUBLE_EQ(agents[0][3].v, 0.0);
  // Agent 1 turns north -> north-west -> west: +45 degrees per step.
  EXPECT_DOUBLE_EQ(agents[1][0].yaw, kPi / 2);
  EXPECT_DOUBLE_EQ(agents[1][0].omega, (kPi / 4) / 0.25);
  EXPECT_DOUBLE_EQ(agents[1][2].yaw, kPi);  // 180 degrees stays +pi: yaw in (-pi, pi]
  EXPECT_DOUBLE_EQ(agents[1][2].omega, 0.0);
  EXPECT_DOUBLE_EQ(agents[1][0].y, 0.25);  // bottom row
  // Agent 2 turns clockwise from east (0) through 315 = -45 to south (270 = -90).
  EXPECT_DOUBLE_EQ(agents[2][0].omega, -(kPi / 4) / 0.25);
  EXPECT_DOUBLE_EQ(agents[2][1].yaw, -kPi / 4);
  EXPECT_DOUBLE_EQ(agents[2][2].yaw, -kPi / 2);
  EXPECT_DOUBLE_EQ(agents[2][3].omega, 0.0);  // the last waypoint
}

TEST_F(TimedTrajectoryTest, BadFramesAndEmptyPlansAreInputErrors) {
  EXPECT_THROW(timed_trajectories(result.plan, grid, result.params, {0.0, 1.0}, "r.txt"), InputError);
  EXPECT_THROW(timed_trajectories(result.plan, grid, result.params, {1.0, -1.0}, "r.txt"), InputError);
  EXPECT_THROW(timed_trajectories(result.plan, grid, result.params, {1.0, NAN}, "r.txt"), InputError);
  EXPECT_THROW(timed_trajectories({}, grid, result.params, frame, "r.txt"), InputError);
}

// The round trip on a real plan: LaCAM on a benchmark map, validated, to
// waypoints and back; and each waypoint's v, omega lead exactly to the next.
TEST(TimedTrajectoryRoundTrip, BenchmarkPlanConvertsBackExactly) {
  auto grid = testing::shared_map("warehouse-10-20-10-2-2");
  for (int trot : {2, 4}) {
    ModelParams params;
    params.trot = trot;
    const Instance instance = generate_instance(grid, 40, params, 3);
    const Result result = solve("lacam", instance, testing::solve_options(0, 30000));
    testing::expect_solved_and_valid(instance, result);
    const TimedFrame frame{0.8, 0.4};
    const auto agents = timed_trajectories(result.plan, *grid, params, frame, "plan");
    EXPECT_EQ(plan_from_timed(agents, *grid, params, frame), result.plan);
    for (const auto& waypoints : agents) {
      for (std::size_t k = 0; k + 1 < waypoints.size(); ++k) {
        const TimedWaypoint &w = waypoints[k], &next = waypoints[k + 1];
        EXPECT_NEAR(next.x, w.x + w.v * frame.step_time * std::cos(w.yaw), 1e-9);
        EXPECT_NEAR(next.y, w.y + w.v * frame.step_time * std::sin(w.yaw), 1e-9);
        EXPECT_NEAR(std::remainder(w.yaw + w.omega * frame.step_time - next.yaw, 2 * kPi), 0.0, 1e-9);
      }
    }
  }
}

TEST_F(TimedTrajectoryTest, ExportCommandsWriteJsonAndCsv) {
  testing::TempDir dir;
  const std::string map = dir.file("m.map", kMap);
  const std::string res = dir.file("r.txt", kResult);
  const auto run = testing::run_cli(
      {"export", "--format", "timed-json", "--cell-size", "0.5", "--step-time", "0.25", "-m", map, res});
  ASSERT_EQ(run.code, 0) << run.err;
  const json doc = json::parse(run.out);
  EXPECT_EQ(doc["frame"]["cell_size"], 0.5);
  EXPECT_EQ(doc["fields"], json({"t", "x", "y", "yaw", "v", "omega"}));
  const auto expected = timed_trajectories(result.plan, grid, result.params, frame, "r.txt");
  std::vector<TimedTrajectory> read(3);
  for (std::size_t i = 0; i < 3; ++i) {
    for (const auto& w : doc["agents"][i]["waypoints"]) {
      read[i].push_back({w[0], w[1], w[2], w[3], w[4], w[5]});
    }
  }
  EXPECT_EQ(plan_from_timed(read, grid, result.params, frame), result.plan);
  EXPECT_DOUBLE_EQ(read[1][0].omega, expected[1][0].omega);

  const auto csv = testing::run_cli({"export", "--format", "timed-csv", "--cell-size", "0.5", "--step-time",
                                     "0.25", "-m", map, res});
  ASSERT_EQ(csv.code, 0) << csv.err;
  std::istringstream lines(csv.out);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "agent,t,x,y,yaw,v,omega");
  std::getline(lines, line);
  EXPECT_EQ(line, "0,0,0.25,1.25,0,0,0");
  int rows = 1;
  while (std::getline(lines, line)) ++rows;
  EXPECT_EQ(rows, 12);  // 3 agents x 4 waypoints
}

TEST_F(TimedTrajectoryTest, ExportFlagsAreCheckedWithOneLine) {
  testing::TempDir dir;
  const std::string map = dir.file("m.map", kMap);
  const std::string res = dir.file("r.txt", kResult);
  auto run = testing::run_cli({"export", "--format", "json", "--step-time", "2", "-m", map, res});
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.err, "error: --cell-size and --step-time apply to --format timed-json and timed-csv only\n");
  run = testing::run_cli({"export", "--format", "timed-csv", "--cell-size", "-1", "-m", map, res});
  EXPECT_EQ(run.code, 2);
  const std::string unsolved = dir.file(
      "u.txt", "agents=1\nmap_file=m.map\nsolver=hand\nsolved=0\nsoc=0\nsoc_lb=2\nmakespan=0\ncomp_time=0\n"
               "vmax=2\ntrot=2\nfollower=forbid\nstarts=(0,0,0,0),\ngoals=(2,0,0,0),\nsolution=\n");
  run = testing::run_cli({"export", "--format", "timed-json", "-m", map, unsolved});
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.err, "error: " + unsolved + ": the result has no plan to export\n");
}

}  // namespace
}  // namespace mawpf
