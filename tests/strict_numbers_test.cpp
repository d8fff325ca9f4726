// Strict numbers everywhere (issue 11): flags, result keys and scenario
// fields accept decimal integers in range, finite numbers, 64-bit unsigned
// decimal seeds; error lines quote at most about 40 characters.
#include <gtest/gtest.h>

#include <limits>

#include "mawpf/io/result_io.hpp"
#include "mawpf/io/text.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

using testing::CliRun;
using testing::run_cli;

TEST(StrictNumbers, IntegersAreDecimalWholeWordsInRange) {
  EXPECT_EQ(parse_int("42"), 42);
  EXPECT_EQ(parse_int("+7"), 7);
  EXPECT_EQ(parse_int("-3"), -3);
  EXPECT_EQ(parse_int("007"), 7);
  for (const char* bad : {"", "10.0", "0xA", "1e3", " 1", "1 ", "2147483648", "--1", "+", "+-1", "٣"}) {
    EXPECT_FALSE(parse_int(bad).has_value()) << bad;
  }
  EXPECT_EQ(parse_int64("9223372036854775807"), std::numeric_limits<long long>::max());
  EXPECT_FALSE(parse_int64("9223372036854775808").has_value());
  EXPECT_FALSE(parse_int64("9e28").has_value());
}

TEST(StrictNumbers, SeedsAreUnsigned64BitDecimals) {
  EXPECT_EQ(parse_uint64("18446744073709551615"), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(parse_uint64("0"), 0u);
  for (const char* bad : {"18446744073709551616", "99999999999999999999", "1e23", "-1", "+1", ".5", "1e3", "0x10"}) {
    EXPECT_FALSE(parse_uint64(bad).has_value()) << bad;
  }
}

TEST(StrictNumbers, DoublesAreFiniteDecimals) {
  EXPECT_EQ(parse_double("22.5"), 22.5);
  EXPECT_EQ(parse_double("1e3"), 1000.0);
  for (const char* bad : {"inf", "-inf", "nan", "1e309", "0x1p3", " 1", "1,5", ""}) {
    EXPECT_FALSE(parse_double(bad).has_value()) << bad;
  }
}

TEST(StrictNumbers, QuotesAreShort) {
  EXPECT_EQ(quote("abc"), "'abc'");
  const std::string q = quote(std::string(300, '9'));
  EXPECT_LT(q.size(), kMaxQuoted + 40);
  EXPECT_NE(q.find("300 characters"), std::string::npos);
}

const char* kMap = "type octile\nheight 3\nwidth 6\nmap\n......\n.@@@@.\n......\n";
const std::string kScen =
    "version 1\n0\tm.map\t6\t3\t0\t0\t5\t2\t9\t0\t180\n0\tm.map\t6\t3\t5\t0\t0\t2\t9\t180\t0\n";

class StrictCli : public ::testing::Test {
 protected:
  void expect_refused(std::vector<std::string> args, const std::string& fragment) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
    EXPECT_LT(r.err.size(), 300u) << r.err;
  }
  std::vector<std::string> solve(std::vector<std::string> more) {
    std::vector<std::string> args = {"solve", "-m", map, "-i", scen, "--solver", "pp", "-o", result};
    args.insert(args.end(), more.begin(), more.end());
    return args;
  }
  testing::TempDir dir;
  std::string map = dir.file("m.map", kMap);
  std::string scen = dir.file("a.scen", kScen);
  std::string result = dir.path("r.txt");
};

// Finding of issue 11: -t inf / 1e309 meant no limit.
TEST_F(StrictCli, TimeLimitMustBeFiniteAndPositive) {
  for (const char* t : {"inf", "1e309", "nan", "0", "-1", "0x10", "1s"}) {
    expect_refused(solve({"-N", "2", "-t", t}), "-t");
  }
  EXPECT_EQ(run_cli(solve({"-N", "2", "-t", "1e3"})).code, 0);
}

// Finding of issue 11: 2^64, 1e23 and -1 silently became 2^64-1.
TEST_F(StrictCli, SeedsMustBe64BitUnsignedDecimals) {
  for (const char* seed : {"18446744073709551616", "1e23", "-1", "0x10", "1.0"}) {
    expect_refused(solve({"-N", "2", "--seed", seed}), "--seed");
    expect_refused({"gen", "-m", map, "-N", "2", "--seed", seed, "-o", dir.path("g.scen")}, "--seed");
  }
  ASSERT_EQ(run_cli(solve({"-N", "2", "--seed", "18446744073709551615"})).code, 0);
  EXPECT_EQ(load_result(result, load_map(map)).keys.at("seed"), "18446744073709551615");
}

TEST_F(StrictCli, IntegerFlagsAreDecimalNotOctalOrHex) {
  for (const char* n : {"2.0", "0x2", "1e0", "", "99999999999999999999"}) expect_refused(solve({"-N", n}), "--agents");
  expect_refused(solve({"-N", "2", "--vmax", "0x2"}), "--vmax");
  // CLI11 alone would read "010" as octal 8.
  ASSERT_NE(run_cli(solve({"-N", "2", "--trot", "010"})).code, 2);
  EXPECT_EQ(load_result(result, load_map(map)).params.trot, 10);
}

TEST_F(StrictCli, HugeArgumentsGiveAShortErrorLine) {
  expect_refused(solve({"-N", std::string(10'000, '7')}), "--agents");
  expect_refused(solve({"-N", "2", "--follower", std::string(10'000, 'f')}), "follower");
  expect_refused({std::string(5'000, 'x')}, "unknown command");
}

std::string solved_result(StrictCli&, const std::string& map, const std::string& scen, const std::string& out) {
  EXPECT_EQ(run_cli({"solve", "-m", map, "-i", scen, "-N", "2", "--solver", "pp", "-o", out}).code, 0);
  return read_file_text(out);
}

std::string with_key(std::string text, const std::string& key, const std::string& value) {
  const auto pos = text.find("\n" + key + "=") + 1;
  const auto end = text.find('\n', pos);
  return text.replace(pos, end - pos, key + "=" + value);
}

// Findings of issue 11: agents=10.0 / 0xA accepted; makespan=9e28 cast out of
// range (undefined behaviour); validate -i aborted on seed=2^67 or .5.
TEST_F(StrictCli, ResultKeysAreStrictIntegers) {
  const std::string text = solved_result(*this, map, scen, result);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"agents", "2.0"}, {"agents", "0x2"}, {"makespan", "9e28"}, {"soc", "1e3"},
      {"soc_lb", "-99999999999999999999"}, {"solved", "1.0"}, {"vmax", "2 "}, {"trot", std::string(300, '2')}};
  for (const auto& [key, value] : bad) {
    expect_refused({"validate", "-m", map, dir.file("bad.txt", with_key(text, key, value))}, "'" + key + "'");
  }
  for (const char* seed : {"99999999999999999999", ".5", "1e3", "-1", "18446744073709551616"}) {
    expect_refused({"validate", "-m", map, dir.file("seed.txt", with_key(text, "seed", seed)), "-i", scen}, "'seed'");
  }
}

// Finding of issue 11: a heading of 1e300 printed a 301-digit number.
TEST_F(StrictCli, ScenarioFieldsAreStrictAndQuotedShort) {
  const std::string head = "version 1\n";
  const auto solve_scen = [&](const std::string& line) {
    return std::vector<std::string>{"solve", "-m", map, "-i", dir.file("x.scen", head + line), "-N", "1",
                                    "--solver", "pp", "-o", result};
  };
  expect_refused(solve_scen("0\tm.map\t6\t3\t0\t0\t5\t2\t9\t1e300\t0\n"), "1e+300");
  for (const std::string& field : {std::string("0xA"), std::string("10.0"), std::string(300, '1')}) {
    expect_refused(solve_scen("0\tm.map\t6\t3\t" + field + "\t0\t5\t2\t9\n"), "start x is not an integer");
  }
  expect_refused(solve_scen("0\tm.map\t6\t3\t0\t0\t5\t2\tinf\n"), "optimal length");
}

// Lifelong, gen-tasks and export take the same strict numbers as solve, and
// the task reader quotes at most kMaxQuoted characters of a bad line.
TEST_F(StrictCli, LifelongGenTasksAndExportFlagsAreStrict) {
  const std::string tasks = dir.file("t.tasks", "tasks 1\n5 0\n0 0\n5 2\n0 2\n");
  const auto lifelong = [&](std::vector<std::string> more) {
    std::vector<std::string> args = {"lifelong", "-m", map, "-i", scen, "-N", "2", "--tasks", tasks, "-o", result};
    args.insert(args.end(), more.begin(), more.end());
    return args;
  };
  for (const char* steps : {"0x10", "1e2", "10.0", "0", "-5", "99999999999999999999"}) {
    expect_refused(lifelong({"--steps", steps}), "--steps");
  }
  for (const char* ms : {"inf", "nan", "1e309", "0", "-1"}) expect_refused(lifelong({"--steps", "5", "--step-time", ms}), "--step-time");
  expect_refused(lifelong({"--steps", "5", "--seed", "-1"}), "--seed");
  expect_refused(lifelong({"--steps", "5", "--horizon", "0x6"}), "--horizon");
  expect_refused(lifelong({"--steps", "5", "--stuck-window", "1e2"}), "--stuck-window");
  expect_refused(lifelong({"--steps", "5", "--max-input-mb", "0"}), "--max-input-mb");
  const auto lacam = [&](const std::string& flag, const std::string& value) {
    return std::vector<std::string>{"solve", "-m", map, "-i", scen, "-N", "2", "--anytime", flag, value, "-o", result};
  };
  expect_refused(lacam("--refine-weight", "nan"), "--refine-weight");
  expect_refused(lacam("--anytime-star-share", "0x1p-1"), "--anytime-star-share");
  expect_refused(lacam("--refine-cap-growth", "1e3"), "--refine-cap-growth");
  expect_refused(lacam("--refine-anneal", "inf"), "--refine-anneal");
  expect_refused(lacam("--refine-blockers-max", "0"), "--refine-blockers-max");
  expect_refused(lacam("--refine-blockers", "2"), "--refine-blockers");
  const CliRun ok = run_cli(lifelong({"--steps", "5", "--step-time", "1e3", "--no-unstick=false"}));
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(load_result(result, load_map(map)).keys.at("unstick"), "1");  // =false means what it says
  for (const char* count : {"0x10", "1e3", "0"}) {
    expect_refused({"gen-tasks", "-m", map, "--count", count, "-o", dir.path("g.tasks")}, "--count");
  }
  const std::string plan = dir.path("p.txt");
  ASSERT_EQ(run_cli({"solve", "-m", map, "-i", scen, "-N", "2", "--solver", "pp", "-o", plan}).code, 0);
  for (const char* flag : {"--cell-size", "--step-time"}) {
    for (const char* bad : {"inf", "nan", "0", "-1", "0x1p3"}) {
      expect_refused({"export", "--format", "timed-json", "-m", map, plan, flag, bad}, flag);
    }
  }
  const std::string long_line = dir.file("long.tasks", "tasks 1\n1 " + std::string(300, '7') + ".5\n");
  expect_refused({"lifelong", "-m", map, "-i", scen, "-N", "2", "--tasks", long_line, "--steps", "5", "-o", result},
                 "long.tasks:2: x and y must be integers");
}

}  // namespace
}  // namespace mawpf
