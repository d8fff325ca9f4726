#include "mawpf/search/exact_distance.hpp"

#include <gtest/gtest.h>

#include "mawpf/io/scenario.hpp"
#include "mawpf/search/distance_table.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

// The bound never exceeds the true distance of any state (admissible), for
// several models, so A* with it returns exact distances.
TEST(ExactDistance, KinematicBoundIsAdmissibleEverywhere) {
  auto grid = testing::shared_map("room-32-32-4");
  for (const ModelParams params : {ModelParams{}, ModelParams{1, 1}, ModelParams{3, 1}, ModelParams{1, 3}}) {
    MotionModel m(*grid, params);
    const Instance instance = generate_instance(grid, 3, params, 11);
    const KinematicBound bound(m);
    for (const AgentState& goal : instance.goals) {
      DistanceTable exact(m, goal);
      DistanceTable capped(m, goal, 4);  // keeps the cell distances
      exact.complete();
      capped.complete();
      const auto& cells = capped.cell_distances();
      long long gap = 0, total = 0;
      for (std::uint32_t i = 0; i < m.num_states(); ++i) {
        const int d = exact.get_index(i);
        if (d == DistanceTable::kUnreachable) continue;
        const AgentState s = m.state_at(i);
        const int b = bound(s, cells[m.passable_index(s.cell)], goal);
        ASSERT_LE(b, d) << "state " << i << " vmax " << params.vmax << " trot " << params.trot;
        gap += d - b;
        total += d;
      }
      // Informative enough to guide A*: a good part of the distance is in the bound
      // (the rest is turns on the way, which it ignores; this map has many).
      EXPECT_LT(static_cast<double>(gap), 0.7 * static_cast<double>(total));
    }
  }
}

// A* gives the full table's distance for every agent of a generated instance
// (the oracle is the backward search of DistanceTable, itself tested against
// a forward BFS), also at other speeds and rotation times.
TEST(ExactDistance, SearchMatchesTheFullTable) {
  auto grid = testing::shared_map("warehouse-10-20-10-2-1");
  for (const ModelParams params : {ModelParams{}, ModelParams{1, 1}, ModelParams{3, 2}}) {
    const Instance instance = generate_instance(grid, 40, params, 3);
    ExactDistanceSearch search(*instance.model);
    for (int i = 0; i < instance.num_agents(); ++i) {
      DistanceTable capped(*instance.model, instance.goals[i], 8);
      capped.get(instance.starts[i]);
      DistanceTable exact(*instance.model, instance.goals[i]);
      const auto d = search.run(capped.cell_distances(), instance.starts[i], instance.goals[i], Deadline());
      ASSERT_TRUE(d.has_value());
      EXPECT_EQ(*d, exact.get(instance.starts[i])) << "agent " << i;
    }
    EXPECT_GT(search.expansions(), 0);
  }
}

TEST(ExactDistance, UnreachableGoal) {
  auto grid = testing::inline_map("..@..");
  MotionModel m(*grid, ModelParams{});
  const AgentState start = testing::at(*grid, 0, 0, 0, 0), goal = testing::at(*grid, 4, 0, 0, 0);
  DistanceTable capped(m, goal, 2);
  capped.complete();
  ExactDistanceSearch search(m);
  EXPECT_EQ(search.run(capped.cell_distances(), start, goal, Deadline()), -1);
  const AgentState near = testing::at(*grid, 3, 0, 0, 0);
  EXPECT_EQ(search.run(capped.cell_distances(), near, goal, Deadline()), 2);
}

// Capped tables (the scalable heuristic) give the same c*_i as exact ones:
// starts within the radius from the table, the others from A*.
TEST(ExactDistance, CappedTablesGiveTheExactStartDistances) {
  auto grid = testing::shared_map("random-32-32-20");
  const Instance instance = generate_instance(grid, 60, ModelParams{}, 7);
  DistanceTables exact(instance), capped(instance, 6);
  const auto a = exact_start_distances(instance, exact, 2, Deadline());
  const auto b = exact_start_distances(instance, capped, 2, Deadline());
  ASSERT_TRUE(a.all_exact() && b.all_exact());
  EXPECT_EQ(a.distances, b.distances);
  EXPECT_EQ(a.distances, exact.start_distances());
  int beyond = 0;
  for (int i = 0; i < instance.num_agents(); ++i) beyond += capped.agent(i).labelled(instance.starts[i]) ? 0 : 1;
  EXPECT_GT(beyond, 0);  // the radius is small enough that A* ran
}

// A budget that is over before any A* ends: the agents beyond the radius
// count with a lower bound (soc_lb_exact=0 in the result), the others stay exact.
TEST(ExactDistance, ExpiredBudgetGivesALowerBoundPerAgent) {
  auto grid = testing::shared_map("random-32-32-20");
  const Instance instance = generate_instance(grid, 60, ModelParams{}, 7);
  DistanceTables exact(instance), capped(instance, 6);
  const auto truth = exact_start_distances(instance, exact, 1, Deadline()).distances;
  int settled = 0;
  const auto cut = exact_start_distances(instance, capped, 1, Deadline(0), [&] { ++settled; });
  int beyond = 0, below = 0;
  for (int i = 0; i < instance.num_agents(); ++i) {
    const bool within = capped.agent(i).labelled(instance.starts[i]);
    beyond += within ? 0 : 1;
    if (within) {
      EXPECT_EQ(cut.distances[i], truth[i]) << "agent " << i;
    }
    EXPECT_LE(cut.distances[i], truth[i]) << "agent " << i;
    EXPECT_GT(cut.distances[i], 0) << "agent " << i;
    below += cut.distances[i] < truth[i] ? 1 : 0;
  }
  EXPECT_GT(beyond, 0);
  EXPECT_EQ(cut.exact_agents, instance.num_agents() - beyond);
  EXPECT_EQ(settled, cut.exact_agents);  // the progress hook counts the agents with c*_i
  EXPECT_GT(below, 0);  // the bound is not c*_i by accident everywhere
}

}  // namespace
}  // namespace mawpf
