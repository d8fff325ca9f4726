#include "mawpf/search/distance_table.hpp"

#include <gtest/gtest.h>

#include <queue>
#include <unordered_map>

#include "mawpf/io/scenario.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

using testing::at;
using testing::inline_map;

// Forward BFS in the state graph: the oracle for the backward, lazy table.
int forward_distance(const MotionModel& m, const AgentState& from, const AgentState& to) {
  std::unordered_map<AgentState, int> dist{{from, 0}};
  std::queue<AgentState> open;
  open.push(from);
  while (!open.empty()) {
    const AgentState s = open.front();
    open.pop();
    if (s == to) return dist[s];
    m.for_each_successor(s, [&](const AgentState& n) {
      if (dist.emplace(n, dist[s] + 1).second) open.push(n);
    });
  }
  return DistanceTable::kUnreachable;
}

TEST(DistanceTable, MovingOneCellFromRestTakesTwoSteps) {
  auto grid = inline_map("...");
  MotionModel m(*grid, ModelParams{});
  DistanceTable table(m, at(*grid, 1, 0, 0, 0));
  EXPECT_EQ(table.get(at(*grid, 1, 0, 0, 0)), 0);
  EXPECT_EQ(table.get(at(*grid, 0, 0, 0, 0)), 2);  // stay+accelerate, forward+decelerate
  EXPECT_EQ(table.get(at(*grid, 0, 0, 0, 1)), 1);
  // Facing west: four rotation steps of 45 degrees, the last one landing on
  // east may accelerate, then forward+decelerate.
  EXPECT_EQ(table.get(at(*grid, 0, 0, 4, 0)), 5);
}

TEST(DistanceTable, UnreachableAndDeadEndStatesReportUnreachable) {
  auto grid = inline_map("..@..");
  MotionModel m(*grid, ModelParams{});
  DistanceTable table(m, at(*grid, 0, 0, 0, 0));
  EXPECT_EQ(table.get(at(*grid, 4, 0, 0, 0)), DistanceTable::kUnreachable);
  EXPECT_EQ(table.get(at(*grid, 1, 0, 0, 1)), DistanceTable::kUnreachable);  // would hit the wall
  EXPECT_EQ(table.get(AgentState{-1, 0, 0}), DistanceTable::kUnreachable);
}

TEST(DistanceTable, LazyBackwardSearchMatchesForwardSearchOnASharedMap) {
  auto grid = testing::shared_map("room-32-32-4");
  for (auto [vmax, trot] : {std::pair{2, 2}, {3, 3}}) {
    ModelParams p;
    p.vmax = vmax;
    p.trot = trot;
    MotionModel m(*grid, p);
    const AgentState goal = at(*grid, 1, 1, 0, 0);
    ASSERT_TRUE(m.is_valid_state(goal));
    DistanceTable table(m, goal);
    int checked = 0;
    for (int c = 0; c < grid->num_cells() && checked < 12; c += 37) {
      if (!grid->passable(c)) continue;
      const AgentState s{c, static_cast<std::uint8_t>(trot), 0};
      EXPECT_EQ(table.get(s), forward_distance(m, s, goal)) << "cell " << c;
      ++checked;
    }
    EXPECT_EQ(checked, 12);
    EXPECT_FALSE(table.is_complete());  // lazy: it stopped early
    table.complete();
    EXPECT_TRUE(table.is_complete());
    EXPECT_LE(table.bytes(), m.num_states() + m.num_states() / m.states_per_cell() * 2 + 64);
  }
}

// Distances above 255 (one byte holds a label's offset from its cell's
// base, LabelStore): a 700-cell corridor, against the forward search.
TEST(DistanceTable, DistancesBeyondOneByteAreExact) {
  auto grid = inline_map(std::string(700, '.'));
  MotionModel m(*grid, ModelParams{});
  const AgentState goal = at(*grid, 0, 0, 0, 0);
  for (const bool guided : {false, true}) {
    DistanceTable table(m, goal, 0, guided ? 699 : -1);
    for (int x : {699, 650, 511, 300, 2}) {
      for (int heading : {0, 2, 4}) {
        const AgentState s = at(*grid, x, 0, heading, 0);
        EXPECT_EQ(table.get(s), forward_distance(m, s, goal)) << "x " << x << " heading " << heading;
      }
    }
    EXPECT_GT(table.get(at(*grid, 699, 0, 0, 0)), 300);
  }
}

// A goal-cell table with an exact radius R: exact up to R, an estimate above
// R beyond it, unreachable where the full table says so, and its reset keeps
// the radius semantics for the next cell.
TEST(DistanceTable, CappedGoalCellTableIsExactUpToItsRadius) {
  auto grid = testing::shared_map("room-32-32-4");
  MotionModel m(*grid, ModelParams{});
  const int radius = 10;
  int goal_cell = 0, far_cell = grid->num_cells() / 2;
  while (!grid->passable(goal_cell)) ++goal_cell;
  while (!grid->passable(far_cell)) ++far_cell;
  for (int cell : {goal_cell, far_cell}) {
    DistanceTable exact(m, DistanceTable::AtRestIn{cell});
    DistanceTable capped(m, DistanceTable::AtRestIn{goal_cell, radius});
    capped.complete();  // labels around the old goal that reset must clear
    capped.reset(DistanceTable::AtRestIn{cell, radius});
    exact.complete();
    capped.complete();
    EXPECT_TRUE(capped.is_capped());
    EXPECT_FALSE(exact.is_capped());
    int near = 0, far = 0;
    for (std::uint32_t i = 0; i < m.num_states(); ++i) {
      const int d = exact.get_index(i), e = capped.get_index(i);
      if (d <= radius) {
        EXPECT_EQ(e, d) << "state " << i;
        ++near;
      } else if (d == DistanceTable::kUnreachable) {
        EXPECT_EQ(e, DistanceTable::kUnreachable) << "state " << i;
      } else {
        EXPECT_GT(e, radius) << "state " << i;
        EXPECT_LT(e, DistanceTable::kUnreachable) << "state " << i;
        ++far;
      }
    }
    EXPECT_GT(near, 0);
    EXPECT_GT(far, near);  // the radius cut most of the search
  }
}

// The same for a goal state (one-shot instances): exact up to R, estimates
// beyond that keep the unreachable states unreachable.
TEST(DistanceTable, CappedGoalStateTableIsExactUpToItsRadius) {
  auto grid = testing::shared_map("random-32-32-20");
  const Instance instance = generate_instance(grid, 4, ModelParams{}, 2);
  const MotionModel& m = *instance.model;
  for (const AgentState& goal : instance.goals) {
    DistanceTable exact(m, goal), capped(m, goal, 12);
    exact.complete();
    capped.complete();
    EXPECT_TRUE(capped.is_capped());
    for (std::uint32_t i = 0; i < m.num_states(); ++i) {
      const int d = exact.get_index(i), e = capped.get_index(i);
      if (d <= 12) {
        EXPECT_EQ(e, d) << "state " << i;
      } else if (d == DistanceTable::kUnreachable) {
        EXPECT_EQ(e, DistanceTable::kUnreachable) << "state " << i;
      } else {
        EXPECT_GT(e, 12) << "state " << i;
      }
    }
  }
}

// On a map large against the radius the labels sit in a diamond of cells
// around the goal (Manhattan distance <= R * Vmax), also one cut by the
// map's border: exact up to R as the full table, an estimate beyond.
TEST(DistanceTable, CappedTableInADiamondWindowIsExactUpToItsRadius) {
  auto grid = testing::shared_map("warehouse-10-20-10-2-1");
  Instance instance = generate_instance(grid, 3, ModelParams{}, 4);
  const MotionModel& m = *instance.model;
  int corner = 0;
  while (!m.is_valid_state(AgentState{corner, 0, 0})) ++corner;  // the first passable cell: a border
  instance.goals.push_back(AgentState{corner, 0, 0});
  for (const int radius : {4, 7}) {
    for (const AgentState& goal : instance.goals) {
      DistanceTable exact(m, goal), capped(m, goal, radius);
      exact.complete();
      capped.complete();
      EXPECT_LT(capped.bytes(), m.num_states() * sizeof(std::uint16_t) / 4 + capped.cell_distances().bytes());
      int near = 0;
      for (std::uint32_t i = 0; i < m.num_states(); ++i) {
        const int d = exact.get_index(i), e = capped.get_index(i);
        if (d <= radius) {
          ASSERT_EQ(e, d) << "radius " << radius << " state " << i;
          ++near;
        } else if (d == DistanceTable::kUnreachable) {
          ASSERT_EQ(e, DistanceTable::kUnreachable) << "state " << i;
        } else {
          ASSERT_GT(e, radius) << "state " << i;
        }
      }
      EXPECT_GT(near, radius);
    }
  }
}

// The refiner's capped tables (FarEstimate::kLowerBound): exact up to R and,
// beyond it, a lower bound on the exact distance (admissible for A*) that is
// at least R + 1; unreachable states stay unreachable.
TEST(DistanceTable, CappedTableWithKinematicBoundIsAdmissible) {
  for (const char* map : {"random-32-32-20", "warehouse-10-20-10-2-1"}) {
    const Instance instance = generate_instance(testing::shared_map(map), 4, ModelParams{}, 3);
    const MotionModel& m = *instance.model;
    DistanceTables bounded(instance, 6, FarEstimate::kLowerBound), ordered(instance, 6);
    for (int a = 0; a < instance.num_agents(); ++a) {
      DistanceTable exact(m, instance.goals[a]);
      exact.complete();
      int far = 0, differs = 0;
      for (std::uint32_t i = 0; i < m.num_states(); ++i) {
        const int d = exact.get_index(i), b = bounded.agent(a).get_index(i);
        if (d <= 6 || d == DistanceTable::kUnreachable) {
          EXPECT_EQ(b, d) << map << " agent " << a << " state " << i;
          continue;
        }
        EXPECT_GE(b, 7) << map << " agent " << a << " state " << i;
        EXPECT_LE(b, d) << map << " agent " << a << " state " << i;
        ++far;
        differs += b != ordered.agent(a).get_index(i);
      }
      EXPECT_GT(far, 0);
      EXPECT_GT(differs, 0);  // not PIBT's estimate
    }
  }
}

// With a readiness probe, an agent's table is its own until the provider has
// one ready, and the provider's from then on.
TEST(DistanceTable, ProviderTablesReplaceOwnOnesWhenReady) {
  const Instance instance = generate_instance(testing::shared_map("random-32-32-20"), 3, ModelParams{}, 5);
  DistanceTables tables(instance, 4, FarEstimate::kLowerBound);
  std::vector<char> ready(3, 0);
  std::vector<std::shared_ptr<DistanceTable>> built(3);
  int asked = 0;
  tables.set_provider(
      [&](int i) {
        ++asked;
        return built[i];
      },
      [&](int i) { return ready[i] != 0; });
  DistanceTable exact(*instance.model, instance.goals[1]);
  DistanceTable* own = &tables.agent(1);
  EXPECT_LE(own->get(instance.starts[0]), exact.get(instance.starts[0]));
  EXPECT_EQ(asked, 0);  // not ready: not asked (no wait)
  EXPECT_EQ(&tables.agent(1), own);
  built[1] = std::make_shared<DistanceTable>(*instance.model, instance.goals[1]);
  ready[1] = 1;
  EXPECT_EQ(&tables.agent(1), built[1].get());
  EXPECT_EQ(asked, 1);
  EXPECT_EQ(&tables.agent(1), built[1].get());
  EXPECT_EQ(asked, 1);  // taken once
  EXPECT_EQ(tables.get(1, instance.starts[0]), exact.get(instance.starts[0]));
}

TEST(DistanceTable, TablesPerAgentGiveTheLowerBound) {
  auto grid = inline_map(".....\n.....");
  Instance instance = make_instance(grid, ModelParams{}, {at(*grid, 0, 0, 0, 0), at(*grid, 4, 1, 4, 0)},
                                    {at(*grid, 1, 0, 0, 0), at(*grid, 3, 1, 4, 0)});
  DistanceTables tables(instance);
  EXPECT_EQ(tables.start_distances(), (std::vector<int>{2, 2}));
  EXPECT_EQ(tables.lower_bound(), 4);
}

TEST(DistanceTable, WarmUpOnTwoThreadsGivesTheSameDistances) {
  auto grid = testing::shared_map("random-32-32-20");
  const Instance instance = generate_instance(grid, 40, ModelParams{}, 5);
  DistanceTables sequential(instance), parallel(instance);
  parallel.warm_up(2, Deadline(60'000));
  EXPECT_EQ(parallel.start_distances(), sequential.start_distances());
  EXPECT_GT(parallel.lower_bound(), 0);
}

// The warm-up margin: every state within c*_i + margin steps of the goal is
// labelled before the search (its values those of a complete table), and a
// state farther away is not yet.
TEST(DistanceTable, WarmUpLabelsEveryStateWithinTheMargin) {
  auto grid = testing::shared_map("random-32-32-20");
  const Instance instance = generate_instance(grid, 6, ModelParams{}, 3);
  const MotionModel& m = *instance.model;
  constexpr int kMargin = 5;
  DistanceTables warmed(instance, 0, FarEstimate::kOrder, /*guided=*/false);
  warmed.warm_up(2, Deadline(60'000), {}, kMargin);
  for (int i = 0; i < instance.num_agents(); ++i) {
    DistanceTable full(m, instance.goals[i]);
    full.complete();
    const int reach = full.get(instance.starts[i]) + kMargin;
    int within = 0, beyond = 0;
    for (std::uint32_t s = 0; s < m.num_states(); ++s) {
      const AgentState state = m.state_at(s);
      const int d = full.get(state);
      if (d <= reach) {
        ++within;
        ASSERT_TRUE(warmed.agent(i).labelled(state)) << "agent " << i << " state " << s;
      } else if (d != DistanceTable::kUnreachable && d > reach + 1) {
        beyond += warmed.agent(i).labelled(state) ? 0 : 1;
      }
    }
    EXPECT_GT(within, 0);
    EXPECT_GT(beyond, 0) << "agent " << i << ": the warm-up searched the whole table";
    for (std::uint32_t s = 0; s < m.num_states(); s += 7) {
      EXPECT_EQ(warmed.agent(i).get(m.state_at(s)), full.get(m.state_at(s)));
    }
  }
}

// 4-connected cell distances from `from` (the oracle of the guided tables' h).
std::vector<int> cell_distances_from(const Grid& grid, int from) {
  std::vector<int> dist(grid.num_cells(), -1);
  std::queue<int> open;
  dist[from] = 0;
  open.push(from);
  while (!open.empty()) {
    const int c = open.front();
    open.pop();
    const int x = grid.x(c), y = grid.y(c);
    for (auto [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
      const int nx = x + dx, ny = y + dy;
      if (nx < 0 || ny < 0 || nx >= grid.width() || ny >= grid.height()) continue;
      const int n = ny * grid.width() + nx;
      if (!grid.passable(n) || dist[n] >= 0) continue;
      dist[n] = dist[c] + 1;
      open.push(n);
    }
  }
  return dist;
}

// A guided table (A* towards a focus cell) gives every state the distance of
// the breadth-first table, read lazily in any order and once complete, for
// several models, and also for a focus the goal cannot reach.
TEST(DistanceTable, GuidedTableMatchesBreadthFirstOnEveryState) {
  auto grid = testing::shared_map("random-32-32-20");
  for (auto [vmax, trot] : {std::pair{2, 2}, {1, 1}, {3, 3}}) {
    ModelParams p;
    p.vmax = vmax;
    p.trot = trot;
    const Instance instance = generate_instance(grid, 4, p, 11 + vmax);
    const MotionModel& m = *instance.model;
    for (int i = 0; i < instance.num_agents(); ++i) {
      DistanceTable bfs(m, instance.goals[i]);
      bfs.complete();
      DistanceTable guided(m, instance.goals[i], 0, instance.starts[i].cell);
      ASSERT_TRUE(guided.is_guided());
      EXPECT_EQ(guided.get(instance.starts[i]), bfs.get(instance.starts[i]));
      // Lazily, in a scattered order (a stride coprime to the state count).
      const std::uint32_t n = m.num_states();
      for (std::uint32_t k = 0, s = 0; k < n / 8; ++k, s = (s + 7919) % n) {
        ASSERT_EQ(guided.get(m.state_at(s)), bfs.get(m.state_at(s))) << "vmax " << vmax << " state " << s;
      }
      guided.complete();
      for (std::uint32_t s = 0; s < n; ++s) ASSERT_EQ(guided.get(m.state_at(s)), bfs.get(m.state_at(s)));
    }
  }
  auto split = inline_map("...@...\n...@...");
  MotionModel m(*split, ModelParams{});
  DistanceTable bfs(m, at(*split, 0, 0, 0, 0));
  DistanceTable guided(m, at(*split, 0, 0, 0, 0), 0, split->width() - 1);  // focus across the wall
  bfs.complete();
  for (std::uint32_t s = 0; s < m.num_states(); ++s) EXPECT_EQ(guided.get(m.state_at(s)), bfs.get(m.state_at(s)));
  EXPECT_EQ(guided.get(at(*split, 6, 0, 0, 0)), DistanceTable::kUnreachable);
}

// A guided table asked first for a state no search reaches completes its
// search inside that query (the open list may end with stale entries of
// states closed already); the answer then comes from the final labels.
TEST(DistanceTable, GuidedTableCompletesInsideAQueryForAnUnreachableState) {
  auto grid = testing::shared_map("random-32-32-20");
  for (auto [vmax, trot] : {std::pair{2, 2}, {1, 1}, {3, 3}}) {
    ModelParams p;
    p.vmax = vmax;
    p.trot = trot;
    const Instance instance = generate_instance(grid, 12, p, 21 + vmax);
    const MotionModel& m = *instance.model;
    for (int i = 0; i < instance.num_agents(); ++i) {
      DistanceTable bfs(m, instance.goals[i]);
      bfs.complete();
      std::uint32_t unreachable = m.num_states();
      for (std::uint32_t s = 0; s < m.num_states() && unreachable == m.num_states(); ++s) {
        if (bfs.get(m.state_at(s)) == DistanceTable::kUnreachable) unreachable = s;
      }
      ASSERT_LT(unreachable, m.num_states());
      DistanceTable guided(m, instance.goals[i], 0, instance.starts[i].cell);
      EXPECT_EQ(guided.get(m.state_at(unreachable)), DistanceTable::kUnreachable);
      EXPECT_TRUE(guided.is_complete());
      EXPECT_EQ(guided.get(instance.starts[i]), bfs.get(instance.starts[i]));
    }
  }
}

// The guided warm-up labels every state within c*_i + margin on a way from
// the start (distance to the goal + ceil(cells from the start / Vmax)), and
// far fewer states than the breadth-first one.
TEST(DistanceTable, GuidedWarmUpLabelsTheCorridorWithinTheMargin) {
  auto grid = testing::shared_map("random-32-32-20");
  const Instance instance = generate_instance(grid, 6, ModelParams{}, 3);
  const MotionModel& m = *instance.model;
  constexpr int kMargin = 5;
  DistanceTables guided(instance), bfs(instance, 0, FarEstimate::kOrder, false);
  guided.warm_up(1, Deadline(60'000), {}, kMargin);
  bfs.warm_up(1, Deadline(60'000), {}, kMargin);
  long long guided_labelled = 0, bfs_labelled = 0;
  for (int i = 0; i < instance.num_agents(); ++i) {
    DistanceTable full(m, instance.goals[i]);
    full.complete();
    const int reach = full.get(instance.starts[i]) + kMargin;
    const std::vector<int> cells = cell_distances_from(*grid, instance.starts[i].cell);
    for (std::uint32_t s = 0; s < m.num_states(); ++s) {
      const AgentState state = m.state_at(s);
      const int d = full.get(state);
      guided_labelled += guided.agent(i).labelled(state) ? 1 : 0;
      bfs_labelled += bfs.agent(i).labelled(state) ? 1 : 0;
      if (d == DistanceTable::kUnreachable || cells[state.cell] < 0) continue;
      if (d + (cells[state.cell] + m.vmax() - 1) / m.vmax() <= reach) {
        ASSERT_TRUE(guided.agent(i).labelled(state)) << "agent " << i << " state " << s;
      }
    }
  }
  EXPECT_LT(guided_labelled, bfs_labelled * 9 / 10);
  EXPECT_EQ(guided.start_distances(), bfs.start_distances());
}

}  // namespace
}  // namespace mawpf
