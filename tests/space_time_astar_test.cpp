#include "mawpf/search/space_time_astar.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "mawpf/io/scenario.hpp"
#include "mawpf/search/distance_table.hpp"
#include "mawpf/search/reservation_table.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

// A search with a kept AStarWorkspace (LaCAM --anytime's refinement) is the
// search without one: same status, path and effort, for plain A* (one heap),
// weighted A* with a tight cost bound (bucketed open list) and with a loose
// one (heap again), while the workspace is reused across agents whose
// tables differ. Agents are planned one by one (prioritized planning).
TEST(SpaceTimeAStar, WorkspaceGivesTheSameSearches) {
  const Instance instance = generate_instance(testing::shared_map("random-32-32-20"), 40,
                                              ModelParams{}, 3);
  DistanceTables tables(instance);
  ReservationTable table(*instance.model);
  AStarWorkspace workspace;
  int found = 0;
  for (int a = 0; a < instance.num_agents(); ++a) {
    SCOPED_TRACE(a);
    const AStarResult plain = space_time_astar(*instance.model, tables.agent(a), table, a,
                                               instance.starts[a], Deadline());
    if (plain.status != AStarStatus::kFound) continue;
    ++found;
    const int optimum = static_cast<int>(plain.path.size()) - 1;
    // 48 * (optimum + 10) < 65,536: buckets; 48 * 5,000 is beyond: one heap.
    for (const AStarLimits& limits : {AStarLimits{}, AStarLimits{optimum + 10, 0, 3.0, true},
                                      AStarLimits{5000, 0, 3.0, true}}) {
      const AStarResult fresh = space_time_astar(*instance.model, tables.agent(a), table, a,
                                                 instance.starts[a], Deadline(), limits);
      const AStarResult kept = space_time_astar(*instance.model, tables.agent(a), table, a,
                                                instance.starts[a], Deadline(), limits, &workspace);
      EXPECT_EQ(fresh.status, kept.status);
      EXPECT_EQ(fresh.path, kept.path);
      EXPECT_EQ(fresh.expansions, kept.expansions);
      EXPECT_EQ(fresh.generated, kept.generated);
      ASSERT_EQ(kept.status, AStarStatus::kFound);
      EXPECT_EQ(kept.path.back(), instance.goals[a]);
      EXPECT_TRUE(table.path_fits(a, kept.path));
    }
    table.reserve_path(a, plain.path);
  }
  EXPECT_GE(found, 30);
}

}  // namespace
}  // namespace mawpf
