#pragma once
// Shared helpers for the tests: inline maps, shared benchmark maps, temp files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "mawpf/cli/cli.hpp"
#include "mawpf/model/grid.hpp"
#include "mawpf/model/instance.hpp"
#include "mawpf/solvers/solver.hpp"
#include "mawpf/validate/validator.hpp"

namespace mawpf::testing {

inline std::shared_ptr<const Grid> inline_map(const std::string& rows_text, const std::string& name = "inline.map") {
  // rows_text: rows separated by '\n'; header is added here.
  int height = 0, width = 0;
  std::size_t begin = 0;
  while (begin < rows_text.size()) {
    std::size_t end = rows_text.find('\n', begin);
    if (end == std::string::npos) end = rows_text.size();
    width = static_cast<int>(end - begin);
    ++height;
    begin = end + 1;
  }
  const std::string text = "type octile\nheight " + std::to_string(height) + "\nwidth " + std::to_string(width) +
                           "\nmap\n" + rows_text + "\n";
  return std::make_shared<const Grid>(parse_map(text, name));
}

inline std::string maps_dir() {
  if (const char* env = std::getenv("MAWPF_MAPS")) return env;
  return MAWPF_MAPS_DIR;
}

inline std::shared_ptr<const Grid> shared_map(const std::string& name) {
  return std::make_shared<const Grid>(load_map(maps_dir() + "/" + name + ".map"));
}

// A fresh directory per test under the system temp dir.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("mawpf-" + std::string(info->test_suite_name()) + "-" + info->name() + "-" +
             std::to_string(::getpid()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string file(const std::string& name, const std::string& content) const {
    const auto p = path_ / name;
    std::ofstream(p, std::ios::binary) << content;
    return p.string();
  }
  std::string path(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline AgentState at(const Grid& g, int x, int y, int heading = 0, int speed = 0) {
  return AgentState{g.cell(x, y), static_cast<std::uint8_t>(heading), static_cast<std::uint8_t>(speed)};
}

// Runs the command line in process: `mawpf ARGS...`.
struct CliRun {
  int code;
  std::string out, err;
};

inline CliRun run_cli(std::vector<std::string> args) {
  args.insert(args.begin(), "mawpf");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  std::ostringstream out, err;
  const int code = cli::run(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

inline SolveOptions solve_options(std::uint64_t seed, double limit_ms) {
  SolveOptions o;
  o.deadline = Deadline(limit_ms);
  o.seed = seed;
  return o;
}

// The oracle: a solver's result must be solved and accepted by the validator.
inline void expect_solved_and_valid(const Instance& instance, const Result& result) {
  ASSERT_EQ(result.status, SolveStatus::kSolved);
  const ValidationReport report = validate_plan(instance, result.plan);
  EXPECT_TRUE(report.valid()) << report.violation->message;
}

// SoC of a solver's plan (SPEC 5).
inline long long soc(const Instance& instance, const Result& result) {
  const std::vector<int> costs = agent_costs(result.plan, instance.goals);
  return std::accumulate(costs.begin(), costs.end(), 0LL);
}

// An integer stat of a result; a missing key fails the test and gives -1.
inline long long stat(const Result& result, const std::string& key) {
  const std::string* v = result.stats.find(key);
  EXPECT_NE(v, nullptr) << key;
  return v ? std::stoll(*v) : -1;
}

}  // namespace mawpf::testing
