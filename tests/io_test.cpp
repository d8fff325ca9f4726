// Map, scenario and result readers: good input parses, bad input throws an
// InputError whose message names file, line and fault.
#include <gtest/gtest.h>

#include "mawpf/util/error.hpp"
#include "mawpf/io/result_io.hpp"
#include "mawpf/io/scenario.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

using testing::at;

const char* kMap = "type octile\nheight 2\nwidth 4\nmap\n..@.\n....\n";

void expect_input_error(const std::function<void()>& f, const std::string& file, int line,
                        const std::string& fragment) {
  try {
    f();
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file);
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line only";
  }
}

TEST(MapReader, ParsesCrlfAndMissingFinalNewline) {
  const Grid g = parse_map("type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n.@T\r\nGS.", "a.map");
  EXPECT_EQ(g.width(), 3);
  EXPECT_EQ(g.height(), 2);
  EXPECT_TRUE(g.passable(0, 0));
  EXPECT_FALSE(g.passable(1, 0));
  EXPECT_FALSE(g.passable(2, 0));
  EXPECT_TRUE(g.passable(0, 1));
  EXPECT_TRUE(g.passable(1, 1));
  EXPECT_FALSE(g.passable(-1, 0));
  EXPECT_EQ(g.num_passable(), 4);
}

TEST(MapReader, RejectsMalformedMaps) {
  expect_input_error([] { parse_map("type octile\nheight 2\nwidth 3\nmap\n...\n..\n", "m"); }, "m", 6,
                     "row has 2 characters");
  expect_input_error([] { parse_map("type octile\nheight 3\nwidth 3\nmap\n...\n...\n", "m"); }, "m", 7,
                     "map ends after 2 of 3 rows");
  expect_input_error([] { parse_map("type octile\nheight x\nwidth 3\nmap\n", "m"); }, "m", 2, "height");
  expect_input_error([] { parse_map("type octile\nheight 1\nwidth 3\nmap\n.x.\n", "m"); }, "m", 5,
                     "invalid map character 'x'");
  expect_input_error([] { parse_map(std::string("type octile\nheight 1\nwidth 3\nmap\n.") + '\0' + ".\n", "m"); }, "m", 5,
                     "byte 0x00");
  expect_input_error([] { parse_map("", "m"); }, "m", 0, "no 'map' line");
  expect_input_error([] { parse_map("\x7f" "ELF\x02\x01\x01", "m"); }, "m", 1, "unexpected map header line");
  expect_input_error([] { load_map("/nonexistent/x.map"); }, "/nonexistent/x.map", 0, "cannot open");
}

TEST(ScenarioReader, ReadsNineAndElevenFieldLines) {
  auto grid = std::make_shared<const Grid>(parse_map(kMap, "m.map"));
  const Scenario scen = parse_scenario(
      "version 1\n0\tm.map\t4\t2\t0\t0\t3\t1\t5.0\t90\t180\n0\tm.map\t4\t2\t1\t1\t0\t1\t3\n", "s.scen");
  ASSERT_EQ(scen.entries.size(), 2u);
  const Instance inst = build_instance(grid, scen, 2, ModelParams{}, 7);
  EXPECT_EQ(inst.starts[0], at(*grid, 0, 0, 2, 0));
  EXPECT_EQ(inst.goals[0], at(*grid, 3, 1, 4, 0));
  // Plain line: headings from the seed, cardinal, and the same for the same seed.
  EXPECT_TRUE(inst.model->is_cardinal(inst.starts[1].heading));
  EXPECT_EQ(build_instance(grid, scen, 2, ModelParams{}, 7).starts, inst.starts);
  EXPECT_EQ(build_instance(grid, scen, 2, ModelParams{}, 7).goals, inst.goals);
}

TEST(ScenarioReader, RejectsBadScenarios) {
  auto grid = std::make_shared<const Grid>(parse_map(kMap, "m.map"));
  auto build = [&](const std::string& text, int n) {
    build_instance(grid, parse_scenario(text, "s"), n, ModelParams{}, 0);
  };
  const std::string head = "version 1\n";
  expect_input_error([&] { build("0\tm\t4\t2\n", 1); }, "s", 1, "version");
  expect_input_error([&] { build(head + "0\tm\t4\t2\t0\t0\t3\n", 1); }, "s", 2, "expected 9 or 11");
  expect_input_error([&] { build(head + "0\tm\t4\t2\t0\tq\t3\t1\t1\n", 1); }, "s", 2, "start y");
  expect_input_error([&] { build(head + "0\tm\t4\t2\t2\t0\t3\t1\t1\n", 1); }, "s", 2, "start (2,0) is on a blocked cell");
  expect_input_error([&] { build(head + "0\tm\t4\t2\t0\t0\t9\t1\t1\n", 1); }, "s", 2, "outside the map");
  expect_input_error([&] { build(head + "0\tm\t4\t2\t0\t0\t3\t1\t1\n0\tm\t4\t2\t0\t0\t1\t1\t1\n", 2); }, "s", 3,
                     "same cell");
  expect_input_error([&] { build(head + "0\tm\t4\t2\t0\t0\t3\t1\t1\n0\tm\t4\t2\t1\t0\t3\t1\t1\n", 2); }, "s", 3,
                     "same goal");
  expect_input_error([&] { build(head + "0\tm\t4\t2\t0\t0\t3\t1\t1\n", 2); }, "s", 2, "only 1");
  expect_input_error([&] { build(head + "0\tm\t5\t2\t0\t0\t3\t1\t1\n", 1); }, "s", 2, "5x2 map");
  expect_input_error([&] { build(head + "0\tm\t4\t2\t0\t0\t3\t1\t1\t30\t0\n", 1); }, "s", 2, "heading");
}

TEST(ScenarioReader, RejectsUnreachableGoal) {
  auto grid = std::make_shared<const Grid>(parse_map("type octile\nheight 1\nwidth 3\nmap\n.@.\n", "m"));
  expect_input_error(
      [&] { build_instance(grid, parse_scenario("version 1\n0\tm\t3\t1\t0\t0\t2\t0\t1\n", "s"), 1, ModelParams{}, 0); },
      "s", 2, "not reachable");
}

TEST(Generator, SameSeedSameInstanceAndAllGoalsReachable) {
  auto grid = testing::shared_map("room-32-32-4");
  const Instance a = generate_instance(grid, 200, ModelParams{}, 3);
  const Instance b = generate_instance(grid, 200, ModelParams{}, 3);
  const Instance c = generate_instance(grid, 200, ModelParams{}, 4);
  EXPECT_EQ(a.starts, b.starts);
  EXPECT_EQ(a.goals, b.goals);
  EXPECT_NE(a.starts, c.starts);
  std::set<int> starts, goals;
  for (int i = 0; i < a.num_agents(); ++i) {
    starts.insert(a.starts[i].cell);
    goals.insert(a.goals[i].cell);
    EXPECT_EQ(grid->components()[a.starts[i].cell], grid->components()[a.goals[i].cell]);
    EXPECT_TRUE(a.model->is_cardinal(a.starts[i].heading));
  }
  EXPECT_EQ(starts.size(), 200u);
  EXPECT_EQ(goals.size(), 200u);
  // Round trip through the scenario format.
  const std::string text = format_scenario(a, std::vector<int>(200, 0));
  const Instance d = build_instance(grid, parse_scenario(text, "x.scen"), 200, ModelParams{}, 99);
  EXPECT_EQ(d.starts, a.starts);
  EXPECT_EQ(d.goals, a.goals);
}

TEST(ResultIo, WritesAndReadsBackEveryField) {
  auto grid = std::make_shared<const Grid>(parse_map(kMap, "m.map"));
  ResultFile r;
  r.agents = 1;
  r.map_file = "m.map";
  r.solver = "pp";
  r.solved = true;
  r.soc = 2;
  r.soc_lb = 2;
  r.makespan = 2;
  r.comp_time_ms = 1.5;
  r.params.trot = 4;  // 22.5-degree headings
  r.starts = {at(*grid, 0, 1, 1, 0)};
  r.goals = {at(*grid, 0, 1, 0, 0)};
  r.plan = {r.starts, r.goals};
  const std::string text = format_result(r, *grid, {{"seed", "3"}});
  EXPECT_NE(text.find("starts=(0,1,22.5,0),\n"), std::string::npos) << text;
  EXPECT_NE(text.find("1:(0,1,0,0),\n"), std::string::npos) << text;
  const ResultFile back = parse_result(text, "r.txt", *grid);
  EXPECT_EQ(back.agents, 1);
  EXPECT_EQ(back.solver, "pp");
  EXPECT_TRUE(back.solved);
  EXPECT_EQ(back.params.trot, 4);
  EXPECT_EQ(back.starts, r.starts);
  EXPECT_EQ(back.plan, r.plan);
  EXPECT_EQ(back.keys.at("seed"), "3");
}

TEST(ResultIo, RejectsMalformedResults) {
  auto grid = std::make_shared<const Grid>(parse_map(kMap, "m.map"));
  const std::string head =
      "agents=1\nmap_file=m.map\nsolver=pp\nsolved=1\nsoc=0\nsoc_lb=0\nmakespan=0\ncomp_time=1\nvmax=2\ntrot=2\n"
      "follower=forbid\n";
  auto parse = [&](const std::string& text) { parse_result(text, "r", *grid); };
  expect_input_error([&] { parse(head); }, "r", 11, "missing required key 'starts'");
  expect_input_error([&] { parse("agents=x\n"); }, "r", 1, "'agents' must be an integer");
  expect_input_error([&] { parse(head + "starts=(0,0,0,0)\ngoals=(0,0,0\nsolution=\n"); }, "r", 13, "expected ','");
  expect_input_error([&] { parse(head + "starts=(0,0,0,0),(1,0,0,0)\ngoals=(0,0,0,0)\nsolution=\n"); }, "r", 12,
                     "2 states for 1 agents");
  expect_input_error([&] { parse(head + "starts=(0,0,0,0)\ngoals=(0,0,0,0)\nsolution=\n0:(0,0,0,0)\n2:(0,0,0,0)\n"); },
                     "r", 16, "expected '1:'");
  expect_input_error([&] { parse(head + "garbage line\n"); }, "r", 12, "expected key=value");
  // Truncated in the middle of a state, and binary noise.
  const std::string full = head + "starts=(0,0,0,0)\ngoals=(0,0,0,0)\nsolution=\n0:(0,0,0,0),\n";
  expect_input_error([&] { parse(full.substr(0, full.size() - 6)); }, "r", 15, "bad heading");
  expect_input_error([&] { parse(std::string("\x89PNG\r\n\x1a\n\0\0", 10)); }, "r", 1, "expected key=value");
}

}  // namespace
}  // namespace mawpf
