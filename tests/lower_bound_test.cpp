// soc_lb within the time limit (issue 11): the cheap admissible bound, the
// deadline-aware table search, and the bound that falls back to it.
#include "mawpf/search/lower_bound.hpp"

#include <gtest/gtest.h>

#include <numeric>

#include "mawpf/io/scenario.hpp"
#include "mawpf/search/distance_table.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

using testing::shared_map;

TEST(LowerBound, CheapBoundNeverExceedsTheExactDistance) {
  for (const ModelParams params : {ModelParams{2, 2}, ModelParams{1, 1}, ModelParams{3, 4}}) {
    const Instance instance = generate_instance(shared_map("warehouse-10-20-10-2-1"), 150, params, 7);
    const std::vector<int> exact = start_distances_low_memory(instance, 2);
    for (int i = 0; i < instance.num_agents(); ++i) {
      const int cheap = cheap_distance_bound(*instance.model, instance.starts[i], instance.goals[i]);
      EXPECT_LE(cheap, exact[i]) << "agent " << i << " vmax " << params.vmax << " trot " << params.trot;
      EXPECT_GT(cheap, 0);
    }
  }
}

TEST(LowerBound, CheapBoundCountsRotationsAndTheFirstAcceleration) {
  const auto grid = testing::inline_map("......");
  const MotionModel model(*grid, ModelParams{2, 2});
  using testing::at;
  // Same cell, half a turn: 4 rotation units at Trot=2.
  EXPECT_EQ(cheap_distance_bound(model, at(*grid, 0, 0, 0), at(*grid, 0, 0, 4)), 4);
  // Five cells east at Vmax 2: 3 moving steps + 1 step to accelerate (exact: 5).
  EXPECT_EQ(cheap_distance_bound(model, at(*grid, 0, 0, 0), at(*grid, 5, 0, 0)), 4);
  DistanceTable table(model, at(*grid, 5, 0, 0));
  EXPECT_GE(table.get(at(*grid, 0, 0, 0)), 4);
}

TEST(LowerBound, ExactWhenTheBudgetAllows) {
  const Instance instance = generate_instance(shared_map("random-32-32-20"), 50, ModelParams{}, 3);
  const std::vector<int> exact = start_distances_low_memory(instance, 2);
  const LowerBound lb = lower_bound_within(instance, Deadline(60'000), 2);
  EXPECT_TRUE(lb.exact);
  EXPECT_EQ(lb.exact_agents, 50);
  EXPECT_EQ(lb.value, std::accumulate(exact.begin(), exact.end(), 0LL));
}

TEST(LowerBound, PastTheDeadlineItIsTheCheapBoundAndMarkedInexact) {
  const Instance instance = generate_instance(shared_map("random-32-32-20"), 50, ModelParams{}, 3);
  const std::vector<int> exact = start_distances_low_memory(instance, 2);
  const LowerBound lb = lower_bound_within(instance, Deadline(0), 2);
  EXPECT_FALSE(lb.exact);
  EXPECT_EQ(lb.exact_agents, 0);
  long long cheap = 0;
  for (int i = 0; i < 50; ++i) cheap += cheap_distance_bound(*instance.model, instance.starts[i], instance.goals[i]);
  EXPECT_EQ(lb.value, cheap);
  EXPECT_LE(lb.value, std::accumulate(exact.begin(), exact.end(), 0LL));
}

TEST(LowerBound, TableSearchStopsAtTheDeadlineAndResumes) {
  const Instance instance = generate_instance(shared_map("warehouse-20-40-10-2-2"), 2, ModelParams{}, 9);
  DistanceTable table(*instance.model, instance.goals[0]);
  EXPECT_FALSE(table.get_within(instance.starts[0], Deadline(0)).has_value());
  const auto later = table.get_within(instance.starts[0], Deadline(60'000));
  ASSERT_TRUE(later.has_value());
  DistanceTable fresh(*instance.model, instance.goals[0]);
  EXPECT_EQ(*later, fresh.get(instance.starts[0]));
}

// Finding of issue 11: warm_up built all 1,600 tables (6 s, 1.9 GB) before it
// looked at the deadline. Now it stops within a table search's stride.
TEST(LowerBound, WarmUpOf1600TablesKeepsTheDeadline) {
  const Instance instance = generate_instance(shared_map("warehouse-20-40-10-2-2"), 1600, ModelParams{}, 1);
  DistanceTables tables(instance);
  const Deadline probe;
  tables.warm_up(2, Deadline(50));
  // Loose bound for a loaded machine and sanitizer builds; before the fix: 6,000 ms.
  EXPECT_LT(probe.elapsed_ms(), 50 + 500);
  EXPECT_LT(tables.bytes(), std::size_t{1600} * 1'240'192 / 2);
}

}  // namespace
}  // namespace mawpf
