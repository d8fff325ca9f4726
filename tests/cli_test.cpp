// The command line end to end, in process: exit codes of SPEC 7 and the
// one-line error for each kind of bad input.
#include "mawpf/cli/cli.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "mawpf/model/grid.hpp"
#include "mawpf/io/result_io.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

using testing::CliRun;
constexpr auto mawpf_cli = testing::run_cli;

// Exit code 2 and exactly one stderr line containing every fragment.
void expect_bad_input(const CliRun& r, const std::vector<std::string>& fragments) {
  EXPECT_EQ(r.code, 2) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
  for (const auto& f : fragments) EXPECT_NE(r.err.find(f), std::string::npos) << "'" << f << "' in " << r.err;
}

const char* kMap = "type octile\nheight 3\nwidth 6\nmap\n......\n.@@@@.\n......\n";
const std::string kScen =
    "version 1\n0\tm.map\t6\t3\t0\t0\t5\t2\t9\t0\t180\n0\tm.map\t6\t3\t5\t0\t0\t2\t9\t180\t0\n";

class CliTest : public ::testing::Test {
 protected:
  testing::TempDir dir;
  std::string map = dir.file("m.map", kMap);
  std::string scen = dir.file("a.scen", kScen);
  std::string result = dir.path("result.txt");
};

TEST_F(CliTest, SolveWritesAResultThatValidates) {
  const CliRun solve = mawpf_cli({"solve", "-m", map, "-i", scen, "-N", "2", "--solver", "pp", "-o", result});
  ASSERT_EQ(solve.code, 0) << solve.err;
  const CliRun check = mawpf_cli({"validate", "-m", map, result, "-i", scen});
  EXPECT_EQ(check.code, 0) << check.out << check.err;
  EXPECT_NE(check.out.find("valid"), std::string::npos);
  const ResultFile r = load_result(result, load_map(map));
  EXPECT_TRUE(r.solved);
  EXPECT_GE(r.soc, r.soc_lb);
  EXPECT_EQ(r.keys.at("status"), "solved");
}

TEST_F(CliTest, LacamGeneratorFlagsSolveAndValidate) {
  for (const char* pass : {"0", "1", "8"}) {
    const CliRun solve = mawpf_cli({"solve", "-m", map, "-i", scen, "-N", "2", "--solver", "lacam", "--free-pass-after",
                                    pass, "--restart-patience", "1000", "-o", result});
    ASSERT_EQ(solve.code, 0) << solve.err;
    const CliRun check = mawpf_cli({"validate", "-m", map, result, "-i", scen});
    EXPECT_EQ(check.code, 0) << check.out << check.err;
  }
}

TEST_F(CliTest, LacamEndgameFlagsSolveAndValidate) {
  for (const char* on : {"0", "1"}) {
    const CliRun solve = mawpf_cli({"solve", "-m", map, "-i", scen, "-N", "2", "--solver", "lacam", "--endgame", on,
                                    "--endgame-patience", "1", "--endgame-max-agents", "2", "--endgame-radius", "3",
                                    "--endgame-region-agents", "10", "--endgame-iterations", "5",
                                    "--endgame-wide-budget", "1000", "--endgame-max-agents-share", "0.5",
                                    "--restart-after-descent", on, "-o", result});
    ASSERT_EQ(solve.code, 0) << solve.err;
    const CliRun check = mawpf_cli({"validate", "-m", map, result, "-i", scen});
    EXPECT_EQ(check.code, 0) << check.out << check.err;
  }
}

TEST_F(CliTest, ThreadsFlagAndSolverProgressOnTheErrorStream) {
  for (const std::string threads : {"1", "3"}) {
    const CliRun solve = mawpf_cli({"solve", "-m", map, "-i", scen, "-N", "2", "--solver", "lns2", "--threads",
                                    threads, "-v", "1", "-o", result});
    ASSERT_EQ(solve.code, 0) << solve.err;
    // The solver's progress line reaches the CLI's error stream, not stderr.
    EXPECT_NE(solve.err.find("lns2: solved after "), std::string::npos) << solve.err;
    EXPECT_EQ(load_result(result, load_map(map)).soc_lb, 22);  // as before soc_lb was typed (98799d9)
  }
  expect_bad_input(mawpf_cli({"solve", "-m", map, "-i", scen, "-N", "2", "--threads", "0", "-o", result}),
                   {"--threads"});
}

TEST_F(CliTest, TamperedResultIsInvalid) {
  ASSERT_EQ(mawpf_cli({"solve", "-m", map, "-i", scen, "-N", "2", "--solver", "pp", "-o", result}).code, 0);
  std::string text = read_file_text(result);
  const auto pos = text.find("soc=");
  text.replace(pos, text.find('\n', pos) - pos, "soc=1");
  const std::string tampered = dir.file("tampered.txt", text);
  const CliRun check = mawpf_cli({"validate", "-m", map, tampered});
  EXPECT_EQ(check.code, 1);
  EXPECT_NE(check.out.find("soc"), std::string::npos) << check.out;
}

TEST_F(CliTest, GenIsDeterministicAndSolvable) {
  const std::string a = dir.path("a1.scen"), b = dir.path("b1.scen");
  std::string rows;
  for (int y = 0; y < 8; ++y) rows += "........\n";
  const std::string big = dir.file("big.map", "type octile\nheight 8\nwidth 8\nmap\n" + rows);
  ASSERT_EQ(mawpf_cli({"gen", "-m", big, "-N", "5", "--seed", "4", "-o", a}).code, 0);
  ASSERT_EQ(mawpf_cli({"gen", "-m", big, "-N", "5", "--seed", "4", "-o", b}).code, 0);
  EXPECT_EQ(read_file_text(a), read_file_text(b));
  const CliRun solve = mawpf_cli({"solve", "-m", big, "-i", a, "-N", "5", "--solver", "pp", "-o", result});
  EXPECT_EQ(solve.code, 0) << solve.err;
  EXPECT_EQ(mawpf_cli({"validate", "-m", big, result, "-i", a}).code, 0);
}

TEST_F(CliTest, BadInputGetsExitCodeTwoAndOneLine) {
  const std::string head = "version 1\n";
  auto solve_with = [&](const std::string& scen_text, const std::string& n) {
    return mawpf_cli({"solve", "-m", map, "-i", dir.file("x.scen", scen_text), "-N", n, "--solver", "pp", "-o", result});
  };
  // Malformed map, truncated map, binary map.
  expect_bad_input(mawpf_cli({"solve", "-m", dir.file("bad.map", "type octile\nheight 3\nwidth 6\nmap\n......\n"), "-i",
                              scen, "-N", "1", "--solver", "pp"}),
                   {"bad.map:6", "map ends after 1 of 3 rows"});
  expect_bad_input(mawpf_cli({"solve", "-m", dir.file("bin.map", std::string("\x7f" "ELF\0\0\x01", 7)), "-i", scen,
                              "-N", "1", "--solver", "pp"}),
                   {"bin.map:1"});
  expect_bad_input(mawpf_cli({"solve", "-m", dir.path("missing.map"), "-i", scen, "-N", "1", "--solver", "pp"}),
                   {"missing.map", "cannot open"});
  // Malformed, truncated and binary scenarios.
  expect_bad_input(solve_with(head + "0\tm.map\t6\t3\t0\t0\t5\n", "1"), {"x.scen:2", "expected 9 or 11"});
  expect_bad_input(solve_with(kScen.substr(0, kScen.size() - 20), "2"), {"x.scen:3"});
  expect_bad_input(solve_with(std::string("\x89PNG\r\n\x1a\n", 8), "1"), {"x.scen:1", "version"});
  // An agent on a blocked cell, two agents on one cell, an unreachable goal, -N too large.
  expect_bad_input(solve_with(head + "0\tm.map\t6\t3\t1\t1\t5\t2\t9\n", "1"), {"x.scen:2", "blocked"});
  expect_bad_input(solve_with(head + "0\tm.map\t6\t3\t0\t0\t5\t2\t9\n0\tm.map\t6\t3\t0\t0\t5\t0\t9\n", "2"),
                   {"x.scen:3", "same cell"});
  const std::string split_map = dir.file("split.map", "type octile\nheight 1\nwidth 3\nmap\n.@.\n");
  expect_bad_input(mawpf_cli({"solve", "-m", split_map, "-i", dir.file("u.scen", head + "0\ts\t3\t1\t0\t0\t2\t0\t1\n"),
                              "-N", "1", "--solver", "pp"}),
                   {"u.scen:2", "not reachable"});
  expect_bad_input(solve_with(kScen, "3"), {"x.scen:3", "only 2"});
  // Bad options.
  expect_bad_input(mawpf_cli({"solve", "-m", map, "-i", scen, "-N", "1", "--frobnicate"}), {"--frobnicate"});
  expect_bad_input(mawpf_cli({"solve", "-m", map, "-i", scen, "-N", "1", "--solver", "magic"}), {"unknown solver"});
  expect_bad_input(mawpf_cli({"solve", "-m", map, "-i", scen, "-N", "1", "--solver", "pp", "--horizon", "5"}),
                   {"--horizon does not apply"});
  expect_bad_input(mawpf_cli({"solve", "-m", map, "-i", scen, "-N", "1", "--solver", "pp", "--free-pass-after", "2"}),
                   {"--free-pass-after does not apply"});
  expect_bad_input(mawpf_cli({"solve", "-m", map, "-i", scen, "-N", "1", "--solver", "pibt", "--restart-patience", "9"}),
                   {"--restart-patience does not apply"});
  expect_bad_input(mawpf_cli({"solve", "-m", map, "-i", scen, "-N", "1", "--restart-patience", "0"}),
                   {"--restart-patience"});
  expect_bad_input(
      mawpf_cli({"solve", "-m", map, "-i", scen, "-N", "1", "--endgame-max-agents-share", "2"}),
      {"--endgame-max-agents-share"});
  expect_bad_input(
      mawpf_cli({"solve", "-m", map, "-i", scen, "-N", "1", "--restart-after-descent", "yes"}),
      {"--restart-after-descent"});
  expect_bad_input(mawpf_cli({"solve", "-m", map, "-i", scen, "-N", "1", "--free-pass-after", "-1"}),
                   {"--free-pass-after"});
  expect_bad_input(mawpf_cli({"solve", "-m", map, "-i", scen, "-N", "1", "--solver", "pp", "--endgame", "1"}),
                   {"--endgame does not apply"});
  expect_bad_input(mawpf_cli({"solve", "-m", map, "-i", scen, "-N", "1", "--endgame-iterations", "0"}),
                   {"--endgame-iterations"});
  expect_bad_input(mawpf_cli({"solve", "-m", map, "-i", scen, "-N", "1", "--endgame-radius", "0"}),
                   {"--endgame-radius"});
  expect_bad_input(mawpf_cli({"solve", "-m", map, "-i", scen, "-N", "1", "--endgame", "maybe"}), {"--endgame"});
  expect_bad_input(mawpf_cli({"solve", "-m", map, "-i", scen, "-N", "1", "--solver", "pp", "--vmax", "0"}),
                   {"--vmax"});
  expect_bad_input(mawpf_cli({"solve", "-m", map, "-i", scen, "-N", "1", "--follower", "sometimes"}), {"follower"});
  expect_bad_input(mawpf_cli({"solve", "-m", map, "-i", scen}), {"--agents is required"});
  expect_bad_input(mawpf_cli({"frobnicate"}), {"unknown command 'frobnicate'"});
}

TEST_F(CliTest, ValidateRejectsUnreadableResults) {
  expect_bad_input(mawpf_cli({"validate", "-m", map, dir.file("r1", "agents=2\nsolver=pp\n")}), {"r1:2", "missing"});
  expect_bad_input(mawpf_cli({"validate", "-m", map, dir.file("r2", std::string("\0\0\0\x01", 4))}), {"r2:1"});
  expect_bad_input(mawpf_cli({"validate", "-m", map, dir.path("none.txt")}), {"none.txt", "cannot open"});
  ASSERT_EQ(mawpf_cli({"solve", "-m", map, "-i", scen, "-N", "2", "--solver", "pp", "-o", result}).code, 0);
  const std::string text = read_file_text(result);
  expect_bad_input(mawpf_cli({"validate", "-m", map, dir.file("trunc.txt", text.substr(0, text.size() - 9))}),
                   {"trunc.txt:"});
}

}  // namespace
}  // namespace mawpf
