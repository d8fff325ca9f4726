#include "solvers/pibt/best_first_candidates.hpp"

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <random>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include "mawpf/search/distance_table.hpp"
#include "solvers/pibt/horizon_paths.hpp"
#include "solvers/pibt/horizon_reservation.hpp"
#include "test_util.hpp"

namespace mawpf::pibt {
namespace {

using testing::shared_map;

constexpr int kHorizon = 6;
using Pair = std::pair<std::uint32_t, std::uint32_t>;  // (first, last) state indices
using Groups = std::vector<std::map<Pair, int>>;       // per group: pair -> moves

AgentState random_state(const MotionModel& m, std::mt19937_64& rng) {
  for (;;) {
    const AgentState s = m.state_at(static_cast<std::uint32_t>(rng() % m.num_states()));
    if (m.stop_path_is_free(s)) return s;
  }
}

// A goal as scenarios give them: at rest, facing a cardinal direction (Trot = 2).
AgentState random_goal(const MotionModel& m, std::mt19937_64& rng) {
  AgentState goal = random_state(m, rng);
  goal.speed = 0;
  goal.heading = static_cast<std::uint8_t>(2 * (rng() % 4));
  return goal;
}

// What every test here searches with: random-64-64-20 at Vmax = 2, Trot = 2.
struct SearchSetup {
  std::shared_ptr<const Grid> grid = shared_map("random-64-64-20");
  MotionModel m{*grid, ModelParams{}};
  HorizonPaths paths{m, kHorizon, true};
  HorizonReservation none{m, kHorizon};
  BestFirstCandidates search{paths, kHorizon};
};

// The full pruned set ranked as PIBT ranks it: groups of equal (distance,
// moves) in increasing order, without the candidates that cannot reach the goal.
Groups full_set_groups(const MotionModel& m, HorizonPaths& paths, DistanceTable& table,
                       const AgentState& start, const HorizonReservation* reservation) {
  const CandidateView cands = paths.get(start);
  std::map<std::pair<int, int>, std::map<Pair, int>> by_key;
  std::vector<AgentState> path(kHorizon);
  for (std::size_t k = 0; k < cands.size(); ++k) {
    cands.path(k, path);
    if (reservation && reservation->collides(start, path)) continue;
    const int d = table.get(path.back());
    if (d == DistanceTable::kUnreachable) continue;
    by_key[{d, cands.moves(k)}][{m.index(path.front()), m.index(path.back())}] = cands.moves(k);
  }
  Groups groups;
  for (auto& [key, group] : by_key) groups.push_back(std::move(group));
  return groups;
}

// Every group the search gives, with each candidate checked: a legal path
// from `start` whose moves and last-state distance are its group's.
Groups best_first_groups(const MotionModel& m, BestFirstCandidates& search, DistanceTable& table,
                         const AgentState& start, const HorizonReservation& reservation) {
  search.begin(start, table, reservation, nullptr);
  Groups groups;
  std::vector<std::uint32_t> leaves;
  std::vector<AgentState> path(kHorizon);
  std::pair<int, int> last_key{-1, -1};
  while (search.next_group(leaves)) {
    std::map<Pair, int> group;
    std::pair<int, int> key{-1, -1};
    for (const std::uint32_t leaf : leaves) {
      search.path(leaf, path);
      AgentState prev = start;
      int moves = 0;
      for (const AgentState& s : path) {
        const auto succ = m.successors(prev);
        EXPECT_NE(std::find(succ.begin(), succ.end(), s), succ.end()) << "not a step of the model";
        moves += s != prev ? 1 : 0;
        prev = s;
      }
      EXPECT_FALSE(reservation.collides(start, path)) << "a candidate collides";
      const std::pair<int, int> this_key{table.get(path.back()), moves};
      if (key.first < 0) key = this_key;
      EXPECT_EQ(key, this_key) << "one group, one (distance, moves)";
      EXPECT_TRUE(group.emplace(Pair{m.index(path.front()), m.index(path.back())}, moves).second)
          << "a (first, last) pair twice";
    }
    EXPECT_LT(last_key, key) << "groups out of ranking order";
    last_key = key;
    groups.push_back(std::move(group));
  }
  return groups;
}

// Without reservations the search gives exactly the full set's candidates,
// group by group in ranking order (random starts and goals on a benchmark map).
TEST(BestFirstCandidates, GivesTheFullSetGroupByGroupInRankingOrder) {
  SearchSetup t;
  auto& [grid, m, paths, none, search] = t;
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 60; ++trial) {
    const AgentState goal = random_goal(m, rng);
    DistanceTable table(m, goal);
    const AgentState start = random_state(m, rng);
    const Groups expected = full_set_groups(m, paths, table, start, nullptr);
    ASSERT_FALSE(expected.empty());
    EXPECT_EQ(best_first_groups(m, search, table, start, none), expected) << "trial " << trial;
  }
}

// With reservations every candidate is free, and every pair whose full-set
// path is free is given with that path's moves (the fewest of any path of
// the pair); pairs whose full-set path collides may come with a free detour.
TEST(BestFirstCandidates, GivesOnlyFreeCandidatesAndEveryFreePairOfTheFullSet) {
  SearchSetup t;
  auto& [grid, m, paths, none, search] = t;
  std::mt19937_64 rng(11);
  int blocked_pairs = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const AgentState goal = random_goal(m, rng);
    DistanceTable table(m, goal);
    const AgentState start = random_state(m, rng);
    // Other agents near the start reserve their stop paths.
    HorizonReservation reservation(m, kHorizon);
    std::vector<AgentState> stop(kHorizon);
    const int x0 = grid->x(start.cell), y0 = grid->y(start.cell);
    for (int agent = 0, tries = 0; agent < 6 && tries < 500; ++tries) {
      const int x = x0 + static_cast<int>(rng() % 9) - 4, y = y0 + static_cast<int>(rng() % 9) - 4;
      if (x < 0 || y < 0 || x >= grid->width() || y >= grid->height() ||
          !grid->passable(grid->cell(x, y)))
        continue;
      const AgentState other{grid->cell(x, y), static_cast<std::uint8_t>(2 * (rng() % 4)), 0};
      if (other.cell == start.cell) continue;
      paths.stop_path(other, stop);
      if (reservation.collides(other, stop)) continue;
      reservation.reserve(agent++, other, stop);
    }
    const Groups free_full = full_set_groups(m, paths, table, start, &reservation);
    const Groups given = best_first_groups(m, search, table, start, reservation);
    std::map<Pair, std::pair<std::size_t, int>> given_at;  // pair -> (group, moves)
    for (std::size_t g = 0; g < given.size(); ++g) {
      for (const auto& [pair, moves] : given[g]) given_at[pair] = {g, moves};
    }
    const Groups all_full = full_set_groups(m, paths, table, start, nullptr);
    std::size_t all_pairs = 0;
    for (const auto& group : all_full) all_pairs += group.size();
    std::size_t free_pairs = 0;
    for (const auto& group : free_full) {
      for (const auto& [pair, moves] : group) {
        ++free_pairs;
        const auto it = given_at.find(pair);
        ASSERT_NE(it, given_at.end())
            << "trial " << trial << ": a free candidate of the full set is missing";
        EXPECT_EQ(it->second.second, moves) << "trial " << trial;
      }
    }
    blocked_pairs += static_cast<int>(all_pairs - free_pairs);
  }
  EXPECT_GT(blocked_pairs, 0) << "the reservations blocked nothing: the test checks nothing";
}

// A constraint on the first state: every candidate starts with it.
TEST(BestFirstCandidates, FixedFirstStateRestrictsEveryCandidate) {
  SearchSetup t;
  auto& [grid, m, paths, none, search] = t;
  std::mt19937_64 rng(3);
  const AgentState goal = random_goal(m, rng);
  DistanceTable table(m, goal);
  const AgentState start = random_state(m, rng);
  const auto succ = paths.successors(m.index(start));
  ASSERT_FALSE(succ.empty());
  const AgentState fixed = m.state_at(succ.back());
  search.begin(start, table, none, &fixed);
  std::vector<std::uint32_t> leaves;
  std::vector<AgentState> path(kHorizon);
  int candidates = 0;
  while (search.next_group(leaves)) {
    for (const std::uint32_t leaf : leaves) {
      search.path(leaf, path);
      EXPECT_EQ(path.front(), fixed);
      ++candidates;
    }
  }
  EXPECT_GT(candidates, 0);
}

}  // namespace
}  // namespace mawpf::pibt
