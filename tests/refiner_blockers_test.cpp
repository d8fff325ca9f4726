// LaCAM's refinement, the blockers neighbourhood (src/solvers/lacam/blockers.hpp).
#include <gtest/gtest.h>

#include "mawpf/search/distance_table.hpp"
#include "mawpf/search/reservation_table.hpp"
#include "mawpf/search/space_time_astar.hpp"
#include "solvers/lacam/blockers.hpp"
#include "solvers/lns2/collision_graph.hpp"
#include "solvers/solver_setup.hpp"
#include "test_util.hpp"

namespace mawpf::lacam {
namespace {

// Agent 1 rests on (3,1) for eight steps, in the middle of agent 0's straight
// route along row 1, then drives one cell north to its goal. Agent 0's path
// is the best one around agent 1 (A* against its reservation). The blockers
// query names agent 1 and a cheaper path for agent 0 that goes through it.
class BlockersTest : public ::testing::Test {
 protected:
  static constexpr int kNorth = 2;  // heading index of 90 degrees with Trot = 2
  BlockersTest()
      : grid_(testing::inline_map(".......\n.......\n.......")),
        instance_(make_instance(grid_, ModelParams{},
                                {testing::at(*grid_, 0, 1, 0), testing::at(*grid_, 3, 1, kNorth)},
                                {testing::at(*grid_, 6, 1, 0), testing::at(*grid_, 3, 0, kNorth)})),
        tables_(instance_),
        table_(*instance_.model),
        pool_(*instance_.model, 2) {
    Path resting(9, instance_.starts[1]);
    resting.push_back(testing::at(*grid_, 3, 1, kNorth, 1));  // stay + accelerate
    resting.push_back(instance_.goals[1]);                    // forward + decelerate
    table_.reserve_path(1, resting);
    pool_.set_path(1, resting);
    AStarResult around = space_time_astar(*instance_.model, tables_.agent(0), table_, 0,
                                          instance_.starts[0], Deadline());
    EXPECT_EQ(around.status, AStarStatus::kFound);
    table_.reserve_path(0, around.path);
    pool_.set_path(0, around.path);
  }
  int cost(int agent) const { return path_cost(pool_.path(agent)); }

  std::shared_ptr<const Grid> grid_;
  Instance instance_;
  DistanceTables tables_;
  ReservationTable table_;
  PathPool pool_;
};

TEST_F(BlockersTest, NamesTheAgentInTheWayAndACheaperPath) {
  ASSERT_GT(cost(0), tables_.get(0, instance_.starts[0]));  // the detour costs something
  const std::size_t entries = table_.num_entries();
  const Blockers found =
      find_blockers(*instance_.model, tables_.agent(0), table_, pool_, instance_.starts[0],
                    BlockersQuery{0, cost(0), 4, 0}, Deadline());
  EXPECT_EQ(found.members, (std::vector<int>{0, 1}));
  ASSERT_FALSE(found.seed_path.empty());
  EXPECT_LT(path_cost(found.seed_path), cost(0));
  EXPECT_EQ(found.seed_path.front(), instance_.starts[0]);
  EXPECT_EQ(found.seed_path.back(), instance_.goals[0]);
  EXPECT_EQ(pool_.colliding_with(0, found.seed_path), (std::vector<int>{1}));
  EXPECT_GT(found.expansions, 0);
  // The table holds agent 0's path again, as before the query.
  EXPECT_EQ(table_.num_entries(), entries);
  table_.remove_path(0, pool_.path(0));
  EXPECT_TRUE(table_.path_fits(0, pool_.path(0)));
  table_.reserve_path(0, pool_.path(0));
}

TEST_F(BlockersTest, NothingWhenTooManyInTheWayOrNoCheaperPath) {
  // The seed alone is all the query may return: agent 1 does not fit.
  EXPECT_TRUE(find_blockers(*instance_.model, tables_.agent(0), table_, pool_, instance_.starts[0],
                            BlockersQuery{0, cost(0), 1, 0}, Deadline())
                  .members.empty());
  // No path of agent 1 arrives before its c*: asked for one cheaper than
  // c*, the query finds none.
  const int c_star = tables_.get(1, instance_.starts[1]);
  const Blockers none =
      find_blockers(*instance_.model, tables_.agent(1), table_, pool_, instance_.starts[1],
                    BlockersQuery{1, c_star, 4, 0}, Deadline());
  EXPECT_TRUE(none.members.empty());
  EXPECT_TRUE(none.seed_path.empty());
}

TEST_F(BlockersTest, TheExpansionCapGivesUp) {
  const Blockers capped =
      find_blockers(*instance_.model, tables_.agent(0), table_, pool_, instance_.starts[0],
                    BlockersQuery{0, cost(0), 4, 1}, Deadline());
  EXPECT_TRUE(capped.members.empty());
  EXPECT_LE(capped.expansions, 2);
}

}  // namespace
}  // namespace mawpf::lacam
