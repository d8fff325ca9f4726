// Tests of the plan validator, the project's oracle: every rule id on a
// tiny hand-made plan, plus a cross-check of the validator's own step rules
// against the MotionModel's successor generation (two independent readings
// of SPEC 3 must agree).
#include "mawpf/validate/validator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <memory>
#include <set>
#include <string>

#include "mawpf/model/grid.hpp"
#include "mawpf/model/instance.hpp"
#include "mawpf/io/result_io.hpp"

namespace mawpf {
namespace {

// A map given by its rows, a model, and a state maker that takes degrees.
struct World {
  explicit World(const std::string& rows, int vmax = 2, int trot = 2,
                 FollowerMode follower = FollowerMode::kForbid) {
    const int width = static_cast<int>(rows.find('\n') == std::string::npos ? rows.size() : rows.find('\n'));
    const int height = static_cast<int>(std::count(rows.begin(), rows.end(), '\n')) + 1;
    const std::string text = "type octile\nheight " + std::to_string(height) + "\nwidth " + std::to_string(width) +
                             "\nmap\n" + rows + "\n";
    grid = std::make_shared<const Grid>(parse_map(text, "validator-test.map"));
    params.vmax = vmax;
    params.trot = trot;
    params.follower = follower;
  }
  AgentState s(int x, int y, double degrees = 0, int v = 0) const {
    const int h = heading_from_degrees(degrees, params.trot);
    EXPECT_GE(h, 0) << "test bug: heading " << degrees;
    return AgentState{grid->cell(x, y), static_cast<std::uint8_t>(h), static_cast<std::uint8_t>(v)};
  }
  // Instance whose starts are Q_0 and goals are Q_k of `plan`.
  Instance instance_for(const std::vector<Config>& plan) const {
    return make_instance(grid, params, plan.front(), plan.back());
  }
  ValidationReport check(const std::vector<Config>& plan) const { return validate_plan(instance_for(plan), plan); }

  std::shared_ptr<const Grid> grid;
  ModelParams params;
};

std::string rule_of(const ValidationReport& r) { return r.valid() ? "valid" : r.violation->rule; }

// rest -> accelerate -> move 1 -> move 2 -> decelerate -> stop, and a
// rotation through 45 degrees that accelerates when it lands on 90.
std::vector<Config> two_agent_plan(const World& w) {
  return {
      {w.s(0, 0, 0, 0), w.s(0, 2, 0, 0)},   {w.s(0, 0, 0, 1), w.s(0, 2, 45, 0)},
      {w.s(1, 0, 0, 2), w.s(0, 2, 90, 1)},  {w.s(3, 0, 0, 1), w.s(0, 1, 90, 0)},
      {w.s(4, 0, 0, 0), w.s(0, 1, 90, 0)},  {w.s(4, 0, 0, 0), w.s(0, 1, 90, 0)},
  };
}

const char* kOpenRows = "......\n......\n......";

TEST(Validator, AcceptsValidMultiAgentPlan) {
  World w(kOpenRows);
  const auto report = w.check(two_agent_plan(w));
  EXPECT_TRUE(report.valid()) << report.violation->message;
  EXPECT_EQ(report.soc, 4 + 3);  // agent 0 rests at its goal from t=4, agent 1 from t=3
  EXPECT_EQ(report.makespan, 5);
}

TEST(Validator, AcceptsRotationWrappingBelowZero) {
  World w("..\n..", 2, 2);
  const auto report = w.check({{w.s(0, 0, 0)}, {w.s(0, 0, 315)}, {w.s(0, 0, 270)}, {w.s(0, 0, 270, 1)},
                               {w.s(0, 1, 270, 0)}});
  EXPECT_EQ(rule_of(report), "valid");
}

TEST(Validator, RejectsEmptyPlanAndWrongAgentCount) {
  World w(kOpenRows);
  const Instance inst = make_instance(w.grid, w.params, {w.s(0, 0)}, {w.s(0, 0)});
  EXPECT_EQ(rule_of(validate_plan(inst, {})), "empty-plan");
  EXPECT_EQ(rule_of(validate_plan(inst, {{w.s(0, 0)}, {w.s(0, 0), w.s(1, 1)}})), "agent-count");
}

TEST(Validator, RejectsAccelerationOnNonCardinalHeading) {
  World w(kOpenRows);
  // rotate to 45 and accelerate in the same step
  auto r = w.check({{w.s(2, 1, 0)}, {w.s(2, 1, 45, 1)}, {w.s(2, 1, 45, 0)}});
  EXPECT_EQ(rule_of(r), "accelerate-non-cardinal");
  EXPECT_EQ(r.violation->step, 0);
  // stay on 45 and accelerate
  r = w.check({{w.s(2, 1, 0)}, {w.s(2, 1, 45)}, {w.s(2, 1, 45, 1)}});
  EXPECT_EQ(rule_of(r), "accelerate-non-cardinal");
  EXPECT_EQ(r.violation->step, 1);
}

TEST(Validator, RejectsRotationWhileMoving) {
  World w(kOpenRows);
  const auto r = w.check({{w.s(0, 0, 0)}, {w.s(0, 0, 0, 1)}, {w.s(1, 0, 45, 0)}});
  EXPECT_EQ(rule_of(r), "rotate-while-moving");
  EXPECT_EQ(r.violation->step, 1);
  EXPECT_EQ(r.violation->agents, std::vector<int>{0});
  EXPECT_EQ(r.violation->message,
            "step 1->2: agent 0: cell (0,0): rotate while moving (turns from 0 degrees to 45 degrees at speed 1; "
            "rotation needs speed 0)");
}

TEST(Validator, RejectsAbruptStopFromSpeedTwo) {
  World w(kOpenRows);
  const auto r = w.check({{w.s(0, 0)}, {w.s(0, 0, 0, 1)}, {w.s(1, 0, 0, 2)}, {w.s(3, 0, 0, 0)}});
  EXPECT_EQ(rule_of(r), "speed-change-too-large");
  EXPECT_EQ(r.violation->step, 2);
}

TEST(Validator, RejectsWrongDistanceSidewaysTeleportAndStayingWhileMoving) {
  World w(kOpenRows);
  const Config start = {w.s(0, 0)}, go = {w.s(0, 0, 0, 1)}, fast = {w.s(1, 0, 0, 2)};
  EXPECT_EQ(rule_of(w.check({start, go, fast, {w.s(2, 0, 0, 1)}})), "illegal-move");  // 1 cell at speed 2
  EXPECT_EQ(rule_of(w.check({start, go, {w.s(0, 1, 0, 1)}})), "illegal-move");        // sideways
  EXPECT_EQ(rule_of(w.check({start, {w.s(2, 0)}})), "illegal-move");                 // teleport at rest
  EXPECT_EQ(rule_of(w.check({start, {w.s(0, 0, 180)}})), "illegal-move");            // 180-degree jump
  EXPECT_EQ(rule_of(w.check({start, go, go})), "stay-while-moving");
}

TEST(Validator, RejectsMoveOverBlockedCell) {
  World w("..@...");
  const auto r = w.check({{w.s(0, 0)}, {w.s(0, 0, 0, 1)}, {w.s(1, 0, 0, 2)}, {w.s(3, 0, 0, 1)}});
  EXPECT_EQ(rule_of(r), "blocked-swept-cell");
  EXPECT_EQ(r.violation->step, 2);
  EXPECT_EQ(r.violation->cell, w.grid->cell(2, 0));
}

TEST(Validator, RejectsVertexCollisionInBothModes) {
  for (auto mode : {FollowerMode::kForbid, FollowerMode::kAllow}) {
    World w("...", 2, 2, mode);
    const auto r = w.check({{w.s(0, 0, 0), w.s(2, 0, 180)}, {w.s(0, 0, 0, 1), w.s(2, 0, 180, 1)},
                            {w.s(1, 0, 0, 0), w.s(1, 0, 180, 0)}});
    EXPECT_EQ(rule_of(r), "vertex-collision");
    EXPECT_EQ(r.violation->agents, (std::vector<int>{0, 1}));
    EXPECT_EQ(r.violation->cell, w.grid->cell(1, 0));
  }
}

TEST(Validator, RejectsSwapInBothModes) {
  for (auto mode : {FollowerMode::kForbid, FollowerMode::kAllow}) {
    World w("..", 2, 2, mode);
    const auto r = w.check({{w.s(0, 0, 0), w.s(1, 0, 180)}, {w.s(0, 0, 0, 1), w.s(1, 0, 180, 1)},
                            {w.s(1, 0, 0, 0), w.s(0, 0, 180, 0)}});
    EXPECT_EQ(rule_of(r), "swap-collision") << to_string(mode);
    EXPECT_EQ(r.violation->step, 1);
  }
}

// Agent 1 follows agent 0 one cell behind.
std::vector<Config> follower_plan(const World& w) {
  return {{w.s(1, 0), w.s(0, 0)}, {w.s(1, 0, 0, 1), w.s(0, 0, 0, 1)}, {w.s(2, 0), w.s(1, 0)}};
}

TEST(Validator, FollowingIsForbiddenUnderForbid) {
  World w("...");
  const auto r = w.check(follower_plan(w));
  EXPECT_EQ(rule_of(r), "follower-collision");
  EXPECT_EQ(r.violation->cell, w.grid->cell(1, 0));
  EXPECT_EQ(r.violation->message,
            "step 1->2: agents 0 and 1: cell (1,0): follower collision (agent 1 enters a cell agent 0 occupies)");
}

TEST(Validator, FollowingIsAcceptedUnderAllow) {
  World w("...", 2, 2, FollowerMode::kAllow);
  const auto r = w.check(follower_plan(w));
  EXPECT_TRUE(r.valid()) << r.violation->message;
  EXPECT_EQ(r.soc, 4);
}

TEST(Validator, TrainOfThreeFollowersUnderBothModes) {
  const std::vector<std::pair<FollowerMode, std::string>> cases = {{FollowerMode::kAllow, "valid"},
                                                                   {FollowerMode::kForbid, "follower-collision"}};
  for (const auto& [mode, expected] : cases) {
    World w("....", 2, 2, mode);
    const auto r = w.check({{w.s(2, 0), w.s(1, 0), w.s(0, 0)},
                            {w.s(2, 0, 0, 1), w.s(1, 0, 0, 1), w.s(0, 0, 0, 1)},
                            {w.s(3, 0), w.s(2, 0), w.s(1, 0)}});
    EXPECT_EQ(rule_of(r), expected);
  }
}

// A closed cycle of straight moves needs at least 4 agents (no axis-aligned
// triangle exists), so the cycle tests use a 2x2 square and a 3x3 ring.
TEST(Validator, CycleOfFollowersAcceptedOnlyUnderAllow) {
  for (auto mode : {FollowerMode::kAllow, FollowerMode::kForbid}) {
    World w("..\n..", 2, 2, mode);
    const auto r = w.check({{w.s(0, 0, 0), w.s(1, 0, 270), w.s(1, 1, 180), w.s(0, 1, 90)},
                            {w.s(0, 0, 0, 1), w.s(1, 0, 270, 1), w.s(1, 1, 180, 1), w.s(0, 1, 90, 1)},
                            {w.s(1, 0, 0), w.s(1, 1, 270), w.s(0, 1, 180), w.s(0, 0, 90)}});
    EXPECT_EQ(rule_of(r), mode == FollowerMode::kAllow ? "valid" : "follower-collision");
  }
}

TEST(Validator, EightAgentRingCycleAcceptedUnderAllow) {
  World w("...\n.@.\n...", 2, 2, FollowerMode::kAllow);
  // Every ring cell holds an agent facing clockwise along the ring.
  const std::vector<std::array<int, 3>> ring = {{0, 0, 0},   {1, 0, 0},   {2, 0, 270}, {2, 1, 270},
                                                {2, 2, 180}, {1, 2, 180}, {0, 2, 90},  {0, 1, 90}};
  std::vector<Config> plan(3);
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const auto& [x, y, deg] = ring[i];
    const auto& next = ring[(i + 1) % ring.size()];
    plan[0].push_back(w.s(x, y, deg));
    plan[1].push_back(w.s(x, y, deg, 1));
    plan[2].push_back(w.s(next[0], next[1], deg));  // one cell ahead, keeping the heading
  }
  const auto r = w.check(plan);
  EXPECT_TRUE(r.valid()) << r.violation->message;
  EXPECT_EQ(r.soc, 8 * 2);
}

TEST(Validator, SpeedTwoConvoyOneCellApartCollidesEvenUnderAllow) {
  // Entered sets of the two agents share (3,0) in the last step (SPEC 4).
  World w(".......", 2, 2, FollowerMode::kAllow);
  const auto r = w.check({{w.s(1, 0), w.s(0, 0)}, {w.s(1, 0, 0, 1), w.s(0, 0, 0, 1)},
                          {w.s(2, 0, 0, 2), w.s(1, 0, 0, 2)}, {w.s(4, 0, 0, 1), w.s(3, 0, 0, 1)}});
  EXPECT_EQ(rule_of(r), "follower-collision");
  EXPECT_EQ(r.violation->step, 2);
  EXPECT_EQ(r.violation->cell, w.grid->cell(3, 0));
}

TEST(Validator, RejectsDrivingThroughAStandingAgentUnderAllow) {
  World w("....", 2, 2, FollowerMode::kAllow);
  const auto r = w.check({{w.s(0, 0), w.s(2, 0)}, {w.s(0, 0, 0, 1), w.s(2, 0)}, {w.s(1, 0, 0, 2), w.s(2, 0)},
                          {w.s(3, 0, 0, 1), w.s(2, 0)}});
  EXPECT_EQ(rule_of(r), "follower-collision");
  EXPECT_EQ(r.violation->cell, w.grid->cell(2, 0));
}

TEST(Validator, RejectsWrongStartAndWrongGoal) {
  World w(kOpenRows);
  const auto plan = two_agent_plan(w);
  Config starts = plan.front(), goals = plan.back();
  starts[1] = w.s(0, 2, 90);
  auto r = validate_plan(make_instance(w.grid, w.params, starts, goals), plan);
  EXPECT_EQ(rule_of(r), "wrong-start");
  EXPECT_EQ(r.violation->agents, std::vector<int>{1});
  goals = plan.back();
  goals[0] = w.s(5, 0);
  r = validate_plan(make_instance(w.grid, w.params, plan.front(), goals), plan);
  EXPECT_EQ(rule_of(r), "wrong-goal");
  EXPECT_EQ(r.violation->step, 5);
}

TEST(Validator, RejectsStartCellsNotDistinct) {
  World w(kOpenRows);
  const auto r = w.check({{w.s(1, 1, 0), w.s(1, 1, 90)}});
  EXPECT_EQ(rule_of(r), "start-cells-not-distinct");
  EXPECT_EQ(r.violation->cell, w.grid->cell(1, 1));
}

TEST(Validator, RejectsInvalidStates) {
  World w("..@");
  const Config start = {w.s(0, 0)};
  AgentState off = w.s(0, 0), bad_heading = w.s(0, 0), too_fast = w.s(0, 0, 0, 1);
  off.cell = -1;
  bad_heading.heading = 0xFF;
  too_fast.speed = 3;
  for (const AgentState& s : {off, bad_heading, too_fast, w.s(2, 0)}) {
    const auto r = validate_plan(make_instance(w.grid, w.params, start, start), {start, {s}, start});
    EXPECT_EQ(rule_of(r), "invalid-state");
    EXPECT_EQ(r.violation->step, 1);
  }
  const auto r = validate_plan(make_instance(w.grid, w.params, {off}, {off}), {{off}});
  EXPECT_EQ(rule_of(r), "invalid-state");
  EXPECT_NE(r.violation->message.find("off the map"), std::string::npos) << r.violation->message;
}

const char* kResultText =
    "agents=2\nmap_file=validator-test.map\nsolver=hand\nsolved=1\nsoc=7\nsoc_lb=7\nmakespan=5\n"
    "comp_time=0.5\nvmax=2\ntrot=2\nfollower=forbid\nstarts=(0,0,0,0),(0,2,0,0),\n"
    "goals=(4,0,0,0),(0,1,90,0),\nsolution=\n"
    "0:(0,0,0,0),(0,2,0,0),\n1:(0,0,0,1),(0,2,45,0),\n2:(1,0,0,2),(0,2,90,1),\n"
    "3:(3,0,0,1),(0,1,90,0),\n4:(4,0,0,0),(0,1,90,0),\n5:(4,0,0,0),(0,1,90,0)\n";

TEST(Validator, ValidatesParsedResultAndItsReportedCosts) {
  World w(kOpenRows);
  const ResultFile result = parse_result(kResultText, "inline-result.txt", *w.grid);
  const Instance inst = make_instance(w.grid, result.params, result.starts, result.goals);
  const auto ok = validate_result(inst, result);
  EXPECT_TRUE(ok.valid()) << ok.violation->message;
  EXPECT_EQ(ok.soc, 7);
  ResultFile bad = result;
  bad.soc = 8;
  EXPECT_EQ(rule_of(validate_result(inst, bad)), "wrong-soc");
  bad = result;
  bad.makespan = 4;
  EXPECT_EQ(rule_of(validate_result(inst, bad)), "wrong-makespan");
  bad = result;
  bad.agents = 3;
  EXPECT_EQ(rule_of(validate_result(inst, bad)), "wrong-agents");
  bad = result;
  bad.solved = false;
  EXPECT_EQ(rule_of(validate_result(inst, bad)), "unsolved-with-plan");
  bad.plan.clear();
  EXPECT_TRUE(validate_result(inst, bad).valid());
  bad = result;
  bad.params.follower = FollowerMode::kAllow;
  EXPECT_EQ(rule_of(validate_result(inst, bad)), "wrong-params");
}

TEST(Validator, ParsedOutOfModelStatesAreInvalidStates) {
  World w(kOpenRows);
  std::string text = kResultText;
  text.replace(text.find("2:(1,0,0,2)"), 11, "2:(9,9,0,2)");  // off the map
  EXPECT_EQ(rule_of(validate_result(make_instance(w.grid, w.params, {w.s(0, 0), w.s(0, 2)},
                                                  {w.s(4, 0), w.s(0, 1, 90)}),
                                    parse_result(text, "r.txt", *w.grid))),
            "invalid-state");
  text = kResultText;
  text.replace(text.find("1:(0,0,0,1),(0,2,45,0)"), 22, "1:(0,0,0,1),(0,2,30,0)");  // off the Trot=2 grid
  const ResultFile r = parse_result(text, "r.txt", *w.grid);
  const auto report = validate_result(make_instance(w.grid, r.params, r.starts, r.goals), r);
  EXPECT_EQ(rule_of(report), "invalid-state");
  EXPECT_EQ(report.violation->step, 1);
}

// The validator's rules and the model's successor generation are two
// independent readings of SPEC 3: they must accept exactly the same steps.
TEST(Validator, StepRulesAgreeWithMotionModelSuccessors) {
  for (auto [vmax, trot] : {std::pair{2, 2}, {1, 1}, {3, 3}}) {
    World w("....\n.@..\n....\n..@.", vmax, trot);
    const MotionModel model(*w.grid, w.params);
    for (std::uint32_t i = 0; i < model.num_states(); ++i) {
      const AgentState from = model.state_at(i);
      const auto succ = model.successors(from);
      const std::set<AgentState> expected(succ.begin(), succ.end());
      for (std::uint32_t j = 0; j < model.num_states(); ++j) {
        const AgentState to = model.state_at(j);
        const bool ok = !validation::check_step(model, from, to) && !validation::check_swept_cells(model, from, to);
        ASSERT_EQ(ok, expected.count(to) == 1) << validation::state_text(from, *w.grid, trot) << " -> "
                                               << validation::state_text(to, *w.grid, trot);
      }
    }
  }
}

TEST(Validator, HandlesManyAgentsAndStepsWithCorrectCosts) {
  // 400 agents, one per row, each creeping east one cell every two steps.
  const int rows = 400, cols = 120;
  std::string text;
  for (int y = 0; y < rows; ++y) text += std::string(cols, '.') + (y + 1 < rows ? "\n" : "");
  World w(text);
  std::vector<Config> plan;
  for (int t = 0; t <= 2 * (cols - 1); ++t) {
    Config q;
    for (int y = 0; y < rows; ++y) q.push_back(w.s(t / 2, y, 0, t % 2));
    plan.push_back(std::move(q));
  }
  const auto r = w.check(plan);
  EXPECT_TRUE(r.valid()) << r.violation->message;
  EXPECT_EQ(r.makespan, 2 * (cols - 1));
  EXPECT_EQ(r.soc, static_cast<long long>(rows) * 2 * (cols - 1));
}

}  // namespace
}  // namespace mawpf
