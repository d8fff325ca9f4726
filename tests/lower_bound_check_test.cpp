// The validator and soc_lb (issue 11): a bound above the plan's cost is
// rejected; `validate --check-lb` recomputes LB and rejects a wrong one.
#include <gtest/gtest.h>

#include "mawpf/io/result_io.hpp"
#include "mawpf/io/scenario.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

using testing::run_cli;

const char* kMap = "type octile\nheight 3\nwidth 6\nmap\n......\n.@@@@.\n......\n";
const std::string kScen =
    "version 1\n0\tm.map\t6\t3\t0\t0\t5\t2\t9\t0\t180\n0\tm.map\t6\t3\t5\t0\t0\t2\t9\t180\t0\n";

std::string with_key(std::string text, const std::string& key, const std::string& value) {
  const auto pos = text.find("\n" + key + "=") + 1;
  const auto end = text.find('\n', pos);
  return text.replace(pos, end - pos, key + "=" + value);
}

class LowerBoundCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(run_cli({"solve", "-m", map, "-i", scen, "-N", "2", "--solver", "pp", "-o", result}).code, 0);
    text = read_file_text(result);
    parsed = load_result(result, load_map(map));
  }
  testing::TempDir dir;
  std::string map = dir.file("m.map", kMap);
  std::string scen = dir.file("a.scen", kScen);
  std::string result = dir.path("r.txt");
  std::string text;
  ResultFile parsed;
};

// Finding of issue 11: a result with soc_lb above soc was accepted.
TEST_F(LowerBoundCheck, SocLbAboveSocIsInvalid) {
  const std::string bad = dir.file("bad.txt", with_key(text, "soc_lb", std::to_string(parsed.soc + 1)));
  const testing::CliRun r = run_cli({"validate", "-m", map, bad});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("soc lb above soc"), std::string::npos) << r.out;
}

TEST_F(LowerBoundCheck, CheckLbAcceptsTheExactBoundAndRejectsAWrongOne) {
  EXPECT_EQ(run_cli({"validate", "-m", map, result, "-i", scen, "--check-lb"}).code, 0);
  ASSERT_GT(parsed.soc_lb, 0);
  const std::string low = dir.file("low.txt", with_key(text, "soc_lb", std::to_string(parsed.soc_lb - 1)));
  // Without --check-lb a smaller (still valid) bound passes; with it, it is wrong.
  EXPECT_EQ(run_cli({"validate", "-m", map, low, "-i", scen}).code, 0);
  const testing::CliRun r = run_cli({"validate", "-m", map, low, "-i", scen, "--check-lb"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("wrong soc lb"), std::string::npos) << r.out;
}

TEST_F(LowerBoundCheck, AnInexactBoundMayBeSmallerButNotLarger) {
  const std::string marked = with_key(text, "status", "solved\nsoc_lb_exact=0");
  const std::string low = dir.file("low.txt", with_key(marked, "soc_lb", std::to_string(parsed.soc_lb - 1)));
  EXPECT_EQ(run_cli({"validate", "-m", map, low, "-i", scen, "--check-lb"}).code, 0);
  ASSERT_LT(parsed.soc_lb, parsed.soc);
  const std::string high = dir.file("high.txt", with_key(marked, "soc_lb", std::to_string(parsed.soc_lb + 1)));
  EXPECT_EQ(run_cli({"validate", "-m", map, high, "-i", scen, "--check-lb"}).code, 1);
}

// An inexact soc_lb from a solve that ran out of time is still a valid bound.
TEST_F(LowerBoundCheck, TimedOutSolveWritesAValidInexactBound) {
  const Instance instance = generate_instance(testing::shared_map("warehouse-20-40-10-2-2"), 400, ModelParams{}, 4);
  const std::string big_scen = dir.file("w.scen", format_scenario(instance, std::vector<int>(400, 0)));
  const std::string big_map = testing::maps_dir() + "/warehouse-20-40-10-2-2.map";
  const std::string out = dir.path("w.txt");
  const testing::CliRun r =
      run_cli({"solve", "-m", big_map, "-i", big_scen, "-N", "400", "--solver", "lacam", "-t", "0.02", "-o", out});
  EXPECT_EQ(r.code, 1) << r.err;
  const ResultFile w = load_result(out, load_map(big_map));
  EXPECT_EQ(w.keys.at("status"), "timeout");
  EXPECT_EQ(w.keys.at("soc_lb_exact"), "0");
  EXPECT_GT(w.soc_lb, 0);
  EXPECT_EQ(run_cli({"validate", "-m", big_map, out, "-i", big_scen, "--check-lb"}).code, 0);
}

}  // namespace
}  // namespace mawpf
