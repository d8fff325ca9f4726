// The refiner's exact tables built on the second core (table_builder.hpp).
#include <gtest/gtest.h>

#include <numeric>

#include "mawpf/io/scenario.hpp"
#include "mawpf/search/distance_table.hpp"
#include "mawpf/solvers/lacam.hpp"
#include "solvers/lacam/table_builder.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

// Whatever the builder has done when a table is asked for (finished it, on
// it, not there yet), the table the refiner gets has the exact distances.
TEST(TableBuilder, TablesTakenOrBuiltHaveExactDistances) {
  const Instance instance =
      generate_instance(testing::shared_map("random-32-32-20"), 30, ModelParams{}, 4);
  std::vector<int> order(30);
  std::iota(order.begin(), order.end(), 0);
  lacam::TableBuilder builder(instance, order, Deadline(60000));
  DistanceTables tables(instance, 0);
  tables.set_provider([&](int i) { return builder.take(i); });
  const MotionModel& model = *instance.model;
  for (int i = 29; i >= 0; --i) {  // the builder's last agents first: it has not reached them
    DistanceTable fresh(model, instance.goals[i]);
    for (int j = 0; j < 30; ++j) {
      EXPECT_EQ(tables.get(i, instance.starts[j]), fresh.get(instance.starts[j]))
          << "agent " << i << ", start of " << j;
    }
  }
  builder.stop();
  EXPECT_GT(builder.built(), 0);
  EXPECT_LT(builder.built(), 30);  // the first asked for were not built yet
}

// An expired deadline: the builder builds nothing, and every table is the
// caller's own.
TEST(TableBuilder, ExpiredDeadlineBuildsNothing) {
  const Instance instance =
      generate_instance(testing::shared_map("random-32-32-20"), 5, ModelParams{}, 4);
  lacam::TableBuilder builder(instance, {0, 1, 2, 3, 4}, Deadline(0));
  builder.stop();
  EXPECT_EQ(builder.built(), 0);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(builder.take(i), nullptr);
}

// A large fleet's run (capped tables): the refiner starts at once and the
// builder fills its exact tables; the plan is valid and cheaper than the first.
TEST(TableBuilder, AnytimeRunWithCappedTables) {
  const Instance instance =
      generate_instance(testing::shared_map("warehouse-10-20-10-2-1"), 20, ModelParams{}, 3);
  // 20 agents: a first plan well within the limit under ThreadSanitizer too.
  SolveOptions o = testing::solve_options(5, 4000);
  o.params.lacam.anytime = true;
  o.params.tables.exact_radius = 8;  // capped, as beyond 2^27 agent-states
  o.threads = 2;
  o.params.lacam.parallel_refine = false;  // the second core is the builder's
  const Result r = lacam::solve(instance, o);
  testing::expect_solved_and_valid(instance, r);
  EXPECT_GT(testing::stat(r, "refine_tables_built"), 0);
  EXPECT_GT(testing::stat(r, "refine_iterations"), 0);
  EXPECT_LE(testing::soc(instance, r), testing::stat(r, "first_solution_soc"));
}

// The same with the refiner waiting for (or building) the exact tables
// instead of searching with bound tables until they come (the ablation).
TEST(TableBuilder, AnytimeRunWithoutBoundTables) {
  const Instance instance =
      generate_instance(testing::shared_map("warehouse-10-20-10-2-1"), 20, ModelParams{}, 3);
  SolveOptions o = testing::solve_options(5, 4000);
  o.params.lacam.anytime = true;
  o.params.tables.exact_radius = 8;
  o.threads = 2;
  o.params.lacam.parallel_refine = false;
  o.params.lacam.refine_bound_tables = false;
  const Result r = lacam::solve(instance, o);
  testing::expect_solved_and_valid(instance, r);
  EXPECT_GT(testing::stat(r, "refine_iterations"), 0);
  EXPECT_LE(testing::soc(instance, r), testing::stat(r, "first_solution_soc"));
}

}  // namespace
}  // namespace mawpf
