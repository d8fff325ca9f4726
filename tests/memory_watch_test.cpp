// The memory budget (issue 11): MemoryWatch and `solve --mem-limit`.
#include "mawpf/util/memory_watch.hpp"

#include <gtest/gtest.h>

#include "mawpf/io/result_io.hpp"
#include "mawpf/io/scenario.hpp"
#include "mawpf/util/deadline.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

TEST(MemoryWatch, ComparesTheResidentSetWithTheBudget) {
  EXPECT_GT(resident_bytes(), std::size_t{1} << 20);  // a running test binary
  MemoryWatch small(1);
  EXPECT_TRUE(small.exceeded());
  EXPECT_TRUE(small.exceeded());  // sticky
  MemoryWatch large(std::size_t{1} << 50);
  EXPECT_FALSE(large.exceeded());
}

TEST(MemoryWatch, ADeadlineWithAnExceededBudgetIsExpired) {
  const Deadline plenty(60'000, std::make_shared<MemoryWatch>(std::size_t{1} << 50));
  EXPECT_FALSE(plenty.expired());
  const Deadline tight(60'000, std::make_shared<MemoryWatch>(1));
  EXPECT_TRUE(tight.expired());
  EXPECT_TRUE(tight.memory_exceeded());
  EXPECT_FALSE(Deadline(60'000).memory_exceeded());
}

// Every solver stops at the budget with status=memory and writes its file.
TEST(MemoryWatch, SolveStopsAtTheBudgetAndWritesTheResult) {
  testing::TempDir dir;
  const std::string map = testing::maps_dir() + "/warehouse-20-40-10-2-2.map";
  const Instance instance = generate_instance(testing::shared_map("warehouse-20-40-10-2-2"), 300, ModelParams{}, 2);
  const std::string scen = dir.file("w.scen", format_scenario(instance, std::vector<int>(300, 0)));
  for (const std::string solver : {"lacam", "pibt", "pp", "lns2"}) {
    const std::string out = dir.path(solver + ".txt");
    const testing::CliRun r =
        testing::run_cli({"solve", "-m", map, "-i", scen, "-N", "300", "--solver", solver, "--mem-limit", "1", "-o", out});
    EXPECT_EQ(r.code, 1) << solver << r.err;
    const ResultFile file = load_result(out, load_map(map));
    EXPECT_EQ(file.keys.at("status"), "memory") << solver;
    EXPECT_FALSE(file.solved);
  }
}

}  // namespace
}  // namespace mawpf
