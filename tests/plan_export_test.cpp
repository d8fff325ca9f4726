// Plan exports (JSON, mapf-visualizer), the viewer page and its embedded
// data, and the `view` / `export` subcommands end to end.
#include "mawpf/io/plan_export.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "mawpf/cli/cli.hpp"
#include "mawpf/util/error.hpp"
#include "mawpf/model/instance.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

using nlohmann::json;

const char* kMap = "type octile\nheight 3\nwidth 5\nmap\n.....\n.....\n.....\n";

// Agent 0 drives two cells east (accelerate, cruise, brake); agent 1 turns
// from north to west through 135 degrees. Valid at Vmax=2, Trot=2.
const char* kHeader =
    "agents=2\nmap_file=m.map\nsolver=hand\nsolved=1\nsoc=5\nsoc_lb=5\nmakespan=3\ncomp_time=0\n"
    "vmax=2\ntrot=2\nfollower=forbid\nstatus=solved\n"
    "starts=(0,0,0,0),(4,2,90,0),\ngoals=(2,0,0,0),(4,2,180,0),\nsolution=\n";
const char* kPlan =
    "0:(0,0,0,0),(4,2,90,0),\n1:(0,0,0,1),(4,2,135,0),\n2:(1,0,0,1),(4,2,180,0),\n3:(2,0,0,0),(4,2,"
    "180,0),\n";

class PlanExportTest : public ::testing::Test {
 protected:
  Grid grid = parse_map(kMap, "m.map");
  ResultFile result = parse_result(std::string(kHeader) + kPlan, "r.txt", grid);
};

TEST_F(PlanExportTest, CostsAreWhenEachAgentSettlesAtItsGoal) {
  EXPECT_EQ(agent_costs(result), (std::vector<long long>{3, 2}));
  ResultFile unfinished =
      parse_result(std::string(kHeader) + "0:(0,0,0,0),(4,2,90,0),\n", "r.txt", grid);
  EXPECT_EQ(agent_costs(unfinished), (std::vector<long long>{-1, -1}));
  ResultFile none = parse_result(kHeader, "r.txt", grid);
  EXPECT_EQ(agent_costs(none), (std::vector<long long>{-1, -1}));
}

TEST_F(PlanExportTest, MapfVisualizerLinesWithOrientations) {
  // 135 degrees is halfway between north and west: the agent was facing
  // north, so it stays Y_MINUS until it reaches west.
  EXPECT_EQ(export_mapf_visualizer(result, grid, "r.txt"),
            "0:(0,0,X_PLUS),(4,2,Y_MINUS),\n"
            "1:(0,0,X_PLUS),(4,2,Y_MINUS),\n"
            "2:(1,0,X_PLUS),(4,2,X_MINUS),\n"
            "3:(2,0,X_PLUS),(4,2,X_MINUS),\n");
  EXPECT_EQ(export_mapf_visualizer(result, grid, "r.txt", false),
            "0:(0,0),(4,2),\n1:(0,0),(4,2),\n2:(1,0),(4,2),\n3:(2,0),(4,2),\n");
}

TEST_F(PlanExportTest, NonCardinalHeadingsRoundToTheNearestCardinal) {
  // Trot=3: 30 degrees is nearer east, 60 nearer north, 300 nearer south, 330 east;
  // Trot=2 from the south: 315 is a tie, the agent keeps Y_PLUS.
  const std::string header3 =
      "agents=1\nmap_file=m.map\nsolver=hand\nsolved=0\nsoc=0\nsoc_lb=0\nmakespan=0\ncomp_time=0\n"
      "vmax=2\ntrot=3\nfollower=forbid\nstarts=(1,1,0,0),\ngoals=(1,1,0,0),\nsolution=\n";
  const ResultFile r3 = parse_result(
      header3 + "0:(1,1,30,0),\n1:(1,1,60,0),\n2:(1,1,300,0),\n3:(1,1,330,0),\n", "r.txt", grid);
  EXPECT_EQ(export_mapf_visualizer(r3, grid, "r.txt"),
            "0:(1,1,X_PLUS),\n1:(1,1,Y_MINUS),\n2:(1,1,Y_PLUS),\n3:(1,1,X_PLUS),\n");
  std::string header2 = header3;
  header2.replace(header2.find("trot=3"), 6, "trot=2");
  const ResultFile r2 =
      parse_result(header2 + "0:(1,1,270,0),\n1:(1,1,315,0),\n2:(1,1,0,0),\n", "r.txt", grid);
  EXPECT_EQ(export_mapf_visualizer(r2, grid, "r.txt"),
            "0:(1,1,Y_PLUS),\n1:(1,1,Y_PLUS),\n2:(1,1,X_PLUS),\n");
  // A tie with no cardinal heading before it goes counter-clockwise-first (to the lower angle).
  const ResultFile tie = parse_result(header2 + "0:(1,1,45,0),\n", "r.txt", grid);
  EXPECT_EQ(export_mapf_visualizer(tie, grid, "r.txt"), "0:(1,1,X_PLUS),\n");
}

TEST_F(PlanExportTest, MapfVisualizerRefusesWhatItCannotWrite) {
  const ResultFile none = parse_result(kHeader, "r.txt", grid);
  EXPECT_THROW(export_mapf_visualizer(none, grid, "r.txt"), InputError);
  const ResultFile off_map =
      parse_result(std::string(kHeader) + "0:(9,9,0,0),(4,2,90,0),\n", "r.txt", grid);
  try {
    export_mapf_visualizer(off_map, grid, "r.txt");
    FAIL() << "no error for an off-map state";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("r.txt:16"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("agent 0"), std::string::npos) << e.what();
  }
}

TEST_F(PlanExportTest, JsonHasTheDocumentedFields) {
  const json j = json::parse(export_plan_json(result, grid));
  EXPECT_EQ(j["format"], "mawpf-plan");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["map_file"], "m.map");
  EXPECT_EQ(j["width"], 5);
  EXPECT_EQ(j["height"], 3);
  EXPECT_EQ(j["model"], json({{"vmax", 2}, {"trot", 2}, {"follower", "forbid"}}));
  EXPECT_EQ(j["soc"], 5);
  EXPECT_EQ(j["makespan"], 3);
  EXPECT_EQ(j["solved"], true);
  EXPECT_EQ(j["num_agents"], 2);
  EXPECT_EQ(j["num_steps"], 4);
  ASSERT_EQ(j["agents"].size(), 2u);
  EXPECT_EQ(j["agents"][0]["id"], 0);
  EXPECT_EQ(j["agents"][0]["cost"], 3);
  EXPECT_EQ(j["agents"][0]["states"], json::parse("[[0,0,0,0],[0,0,0,1],[1,0,0,1],[2,0,0,0]]"));
  EXPECT_EQ(j["agents"][1]["states"][1], json::parse("[4,2,135,0]"));
  EXPECT_EQ(j["agents"][1]["goal"], json::parse("[4,2,180,0]"));
}

TEST_F(PlanExportTest, JsonWritesFractionalDegreesAndNullForOutOfModelValues) {
  std::string text = std::string(kHeader) + kPlan;
  text.replace(text.find("trot=2"), 6, "trot=4");
  const std::string from = "1:(0,0,0,1),";
  text.replace(text.find(from), from.size(), "1:(7,7,22.5,1),");
  const json j = json::parse(export_plan_json(parse_result(text, "r.txt", grid), grid));
  EXPECT_EQ(j["agents"][0]["states"][1], json::parse("[null,null,22.5,1]"));
  EXPECT_EQ(j["agents"][0]["cost"], 3);
}

// Decodes the viewer's packed state (docs/viewer.md) back into x, y, h, v.
std::vector<int> unpack(long long p, int width, int trot, int vmax) {
  const long long k = (4LL * trot + 1) * (vmax + 2);
  const long long cell = p / k, rest = p % k;
  return {static_cast<int>(cell % width), static_cast<int>(cell / width),
          static_cast<int>(rest / (vmax + 2)), static_cast<int>(rest % (vmax + 2))};
}

TEST_F(PlanExportTest, ViewerDataRoundTrips) {
  const json d = json::parse(viewer_data_json(result, grid, std::nullopt, "t"));
  EXPECT_EQ(d["n"], 2);
  EXPECT_EQ(d["steps"], 4);
  EXPECT_EQ(d["map"], json::parse(R"([".....",".....","....."])"));
  EXPECT_TRUE(d["violation"].is_null());
  ASSERT_EQ(d["states"].size(), 8u);
  for (int t = 0; t < 4; ++t) {
    for (int i = 0; i < 2; ++i) {
      const AgentState& s = result.plan[t][i];
      const auto got = unpack(d["states"][t * 2 + i].get<long long>(), 5, 2, 2);
      EXPECT_EQ(got, (std::vector<int>{grid.x(s.cell), grid.y(s.cell), s.heading, s.speed}))
          << t << " " << i;
    }
  }
  EXPECT_EQ(d["costs"], json::parse("[3,2]"));
}

TEST_F(PlanExportTest, ViewerDataCarriesTheViolationAndShowsStartsWithoutAPlan) {
  Violation v{1, {0, 1}, grid.cell(2, 0), "vertex-collision", "step 1->2: agents 0 and 1: boom"};
  const json d = json::parse(viewer_data_json(result, grid, v, "t"));
  EXPECT_EQ(d["violation"]["step"], 1);
  EXPECT_EQ(d["violation"]["agents"], json::parse("[0,1]"));
  EXPECT_EQ(d["violation"]["cell"], json::parse("[2,0]"));
  EXPECT_EQ(d["violation"]["message"], v.message);
  const ResultFile none = parse_result(kHeader, "r.txt", grid);
  const json e = json::parse(viewer_data_json(none, grid, std::nullopt, "t"));
  EXPECT_EQ(e["has_plan"], false);
  EXPECT_EQ(e["steps"], 1);
  EXPECT_EQ(e["states"], e["starts"]);
}

TEST_F(PlanExportTest, PageIsSelfContainedAndCannotBeBrokenByItsData) {
  const std::string title = "</script><script>alert(1)</script> /*MAWPF:JS*/";
  const std::string page = render_viewer_html(result, grid, std::nullopt, title);
  EXPECT_EQ(page.find("/*MAWPF:CSS*/"), std::string::npos);
  EXPECT_EQ(page.find("alert(1)</script>"), std::string::npos);
  EXPECT_NE(page.find("mawpfViewer"), std::string::npos);  // the JS is in
  EXPECT_NE(page.find("#timeline"), std::string::npos);    // the CSS is in
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  std::size_t closes = 0;
  for (auto pos = page.find("</script>"); pos != std::string::npos;
       pos = page.find("</script>", pos + 1))
    ++closes;
  EXPECT_EQ(closes, 2u);  // the data element and the code element
}

using testing::CliRun;
constexpr auto mawpf_cli = testing::run_cli;

void expect_one_line_error(const CliRun& r, const std::string& fragment) {
  EXPECT_EQ(r.code, 2) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
}

class ViewCliTest : public ::testing::Test {
 protected:
  testing::TempDir dir;
  std::string map = dir.file("m.map", kMap);
  std::string result = dir.file("r.txt", std::string(kHeader) + kPlan);
};

TEST_F(ViewCliTest, ViewWritesOnePage) {
  const std::string page = dir.path("plan.html");
  const CliRun r = mawpf_cli({"view", "-m", map, result, "-o", page});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("valid"), std::string::npos) << r.out;
  EXPECT_NE(read_file_text(page).find("\"title\":\"r.txt on m.map\""), std::string::npos);
}

TEST_F(ViewCliTest, AnInvalidPlanStillOpensWithItsViolation) {
  // Agent 0 jumps from (0,0) to (2,2) in step 0->1.
  std::string text = std::string(kHeader) + kPlan;
  text.replace(text.find("1:(0,0,0,1)"), 11, "1:(2,2,0,1)");
  const std::string bad = dir.file("bad.txt", text);
  const CliRun check = mawpf_cli({"validate", "-m", map, bad});
  ASSERT_EQ(check.code, 1);
  const std::string message =
      check.out.substr(std::string("invalid: ").size(), check.out.size() - 10);
  const std::string page = dir.path("bad.html");
  const CliRun r = mawpf_cli({"view", "-m", map, bad, "-o", page});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("invalid"), std::string::npos);
  EXPECT_NE(read_file_text(page).find(message), std::string::npos) << message;
}

TEST_F(ViewCliTest, ExportWritesBothFormats) {
  const CliRun vis = mawpf_cli({"export", "--format", "mapf-visualizer", "-m", map, result});
  ASSERT_EQ(vis.code, 0) << vis.err;
  EXPECT_EQ(vis.out.substr(0, 26), "0:(0,0,X_PLUS),(4,2,Y_MINU");
  const std::string out = dir.path("plan.json");
  ASSERT_EQ(mawpf_cli({"export", "--format", "json", "-m", map, result, "-o", out}).code, 0);
  EXPECT_EQ(json::parse(read_file_text(out))["makespan"], 3);
}

TEST_F(ViewCliTest, BadInputIsOneLineAndExitCodeTwo) {
  expect_one_line_error(mawpf_cli({"view", "-m", dir.path("none.map"), result}), "none.map");
  expect_one_line_error(mawpf_cli({"view", "-m", map, dir.path("none.txt")}), "none.txt");
  const std::string broken = dir.file("broken.txt", std::string(kHeader) + "0:(0,0,0,0)\n");
  expect_one_line_error(mawpf_cli({"view", "-m", map, broken, "-o", dir.path("x.html")}),
                        "broken.txt:16");
  expect_one_line_error(mawpf_cli({"export", "--format", "svg", "-m", map, result}), "svg");
  expect_one_line_error(mawpf_cli({"export", "-m", map, result}), "--format");
  expect_one_line_error(
      mawpf_cli({"export", "--format", "json", "--no-orientation", "-m", map, result}),
      "--no-orientation");
  const std::string none = dir.file("none-plan.txt", kHeader);
  expect_one_line_error(mawpf_cli({"export", "--format", "mapf-visualizer", "-m", map, none}),
                        "no plan");
  expect_one_line_error(mawpf_cli({"view", "-m", map, result, "-o", dir.path("no/such/dir.html")}),
                        "dir.html");
}

}  // namespace
}  // namespace mawpf
