#include "solvers/pibt/pibt_generator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <utility>

#include "solvers/pibt/horizon_paths.hpp"
#include "solvers/pibt/horizon_reservation.hpp"
#include "mawpf/io/scenario.hpp"
#include "mawpf/validate/validator.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

using testing::at;
using testing::inline_map;
using testing::shared_map;

ModelParams model(FollowerMode mode = FollowerMode::kForbid) {
  ModelParams p;
  p.follower = mode;
  return p;
}

SolveOptions options(std::uint64_t seed, double limit_ms = 20000) {
  return testing::solve_options(seed, limit_ms);
}

constexpr auto expect_valid = testing::expect_solved_and_valid;

// Independent pairwise check of one step (SPEC 4) with MotionModel::swept_cells.
bool step_collides(const MotionModel& m, const AgentState& fa, const AgentState& ta, const AgentState& fb,
                   const AgentState& tb) {
  const auto sa = m.swept_cells(fa.cell, ta.cell), sb = m.swept_cells(fb.cell, tb.cell);
  if (m.params().follower == FollowerMode::kForbid) {
    for (int c : sa) {
      if (std::find(sb.begin(), sb.end(), c) != sb.end()) return true;
    }
    return false;
  }
  auto entered = [](const std::vector<int>& swept, int from, int to) {
    if (from == to) return std::set<int>{from};
    std::set<int> e(swept.begin(), swept.end());
    e.erase(from);
    return e;
  };
  const auto ea = entered(sa, fa.cell, ta.cell), eb = entered(sb, fb.cell, tb.cell);
  for (int c : ea) {
    if (eb.count(c)) return true;
  }
  return ea.count(fb.cell) && eb.count(fa.cell);
}

TEST(PibtHorizonPaths, CandidatesAreLegalAndPrunedByEnds) {
  auto grid = inline_map("......\n......\n......\n......");
  MotionModel m(*grid, model());
  const AgentState start = at(*grid, 2, 1, 0, 0);
  HorizonPaths pruned(m, 4, true), all(m, 4, false);
  const CandidateView p = pruned.get(start);
  const CandidateView a = all.get(start);
  ASSERT_GT(p.size(), 0u);
  EXPECT_LT(p.size(), a.size());
  std::set<std::pair<AgentState, AgentState>> ends;
  std::vector<AgentState> path(4);
  for (std::size_t k = 0; k < p.size(); ++k) {
    p.path(k, path);
    AgentState prev = start;
    int moves = 0;
    for (const AgentState& s : path) {
      const auto succ = m.successors(prev);
      ASSERT_NE(std::find(succ.begin(), succ.end(), s), succ.end());
      moves += s != prev;
      prev = s;
    }
    EXPECT_EQ(moves, p.moves(k));
    EXPECT_EQ(p.first(k), path.front());
    EXPECT_TRUE(m.stop_path_is_free(path.back()));
    EXPECT_TRUE(ends.insert({path.front(), path.back()}).second) << "duplicate (first, last)";
  }
  // Every (first, last) pair of the full enumeration survives with its fewest moves.
  std::map<std::pair<AgentState, AgentState>, int> best;
  for (std::size_t k = 0; k < a.size(); ++k) {
    a.path(k, path);
    auto key = std::pair{path.front(), path.back()};
    auto it = best.find(key);
    if (it == best.end() || it->second > a.moves(k)) best[key] = a.moves(k);
  }
  EXPECT_EQ(best.size(), p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    p.path(k, path);
    EXPECT_EQ(best[std::pair(path.front(), path.back())], p.moves(k));
  }
}

// The nodes are numbered depth-first: each node's subtree is the range of ids
// from it to subtree_end, parents come first, and the first states' trees
// follow each other. any_free_candidate skips a blocked step's range on this.
TEST(PibtHorizonPaths, NodesAreInDepthFirstPreorder) {
  auto grid = shared_map("warehouse-20-40-10-2-2");
  MotionModel m(*grid, model());
  const AgentState start = at(*grid, 1, 1, 0, 0);
  for (const bool prune : {true, false}) {
    SCOPED_TRACE(prune ? "pruned" : "all");
    HorizonPaths paths(m, prune ? 6 : 4, prune);
    const CandidateView v = paths.get(start);
    const auto nodes = static_cast<std::uint32_t>(v.num_nodes());
    ASSERT_GT(nodes, 10u);
    const auto descends_from = [&](std::uint32_t node, std::uint32_t ancestor) {
      for (; node != CandidateSet::kRoot; node = v.parent(node)) {
        if (node == ancestor) return true;
      }
      return false;
    };
    std::uint32_t roots_end = 0;
    for (std::uint32_t n = 0; n < nodes; ++n) {
      const std::uint32_t parent = v.parent(n);
      if (parent == CandidateSet::kRoot) {
        EXPECT_EQ(n, roots_end);  // a root's tree starts where the one before ended
        roots_end = v.subtree_end(n);
      } else {
        EXPECT_LT(parent, n);
      }
      ASSERT_GT(v.subtree_end(n), n);
      ASSERT_LE(v.subtree_end(n), nodes);
      for (std::uint32_t d = n; d < v.subtree_end(n); ++d) {
        EXPECT_TRUE(descends_from(d, n));
      }
      if (v.subtree_end(n) < nodes) {
        EXPECT_FALSE(descends_from(v.subtree_end(n), n));
      }
    }
    EXPECT_EQ(roots_end, nodes);
  }
}

// Starts whose windows look the same share one enumeration, placed at each
// start: the same candidates shifted by the cell offset, all of them legal.
TEST(PibtHorizonPaths, StartsWithTheSameWindowShareOneSet) {
  std::string rows;
  for (int y = 0; y < 40; ++y) rows += std::string(60, '.') + (y + 1 < 40 ? "\n" : "");
  auto grid = inline_map(rows);
  MotionModel m(*grid, model());
  HorizonPaths paths(m, 4, true);
  const AgentState a = at(*grid, 20, 20, 0, 1), b = at(*grid, 35, 18, 0, 1);  // interior cells
  const CandidateView va = paths.get(a);
  EXPECT_EQ(paths.enumerations(), 1);
  const CandidateView vb = paths.get(b);
  EXPECT_EQ(paths.enumerations(), 1);  // shared
  ASSERT_EQ(va.size(), vb.size());
  std::vector<AgentState> pa(4), pb(4);
  const int shift = b.cell - a.cell;
  for (std::size_t k = 0; k < va.size(); ++k) {
    va.path(k, pa);
    vb.path(k, pb);
    AgentState prev = b;
    for (int t = 0; t < 4; ++t) {
      EXPECT_EQ(pb[t].cell, pa[t].cell + shift);
      EXPECT_EQ(pb[t].heading, pa[t].heading);
      EXPECT_EQ(pb[t].speed, pa[t].speed);
      const auto succ = m.successors(prev);
      ASSERT_NE(std::find(succ.begin(), succ.end(), pb[t]), succ.end());
      prev = pb[t];
    }
    EXPECT_EQ(vb.last_index(k), m.index(pb.back()));
  }
  // A start next to the border sees another window: its own enumeration.
  paths.get(at(*grid, 1, 20, 0, 1));
  EXPECT_EQ(paths.enumerations(), 2);
}

TEST(PibtHorizonPaths, StopPathIsPaddedWithStays) {
  auto grid = inline_map("......");
  MotionModel m(*grid, model());
  HorizonPaths paths(m, 4, true);
  std::vector<AgentState> out(4);
  paths.stop_path(at(*grid, 0, 0, 0, 2), out);
  EXPECT_EQ(out[0], at(*grid, 2, 0, 0, 1));
  EXPECT_EQ(out[1], at(*grid, 3, 0, 0, 0));
  EXPECT_EQ(out[2], out[1]);
  EXPECT_EQ(out[3], out[1]);
}

TEST(PibtHorizonReservation, ForbidDetectsFollowingAndUndoRestores) {
  auto grid = inline_map("......");
  MotionModel m(*grid, model());
  HorizonReservation r(m, 2);
  // Agent 0 leaves cell 1 eastwards at speed 1; agent 1 enters cell 1 in step 0.
  const AgentState a0 = at(*grid, 1, 0, 0, 1);
  const std::vector<AgentState> p0 = {at(*grid, 2, 0, 0, 0), at(*grid, 2, 0, 0, 0)};
  const AgentState a1 = at(*grid, 0, 0, 0, 1);
  const std::vector<AgentState> p1 = {at(*grid, 1, 0, 0, 0), at(*grid, 1, 0, 0, 0)};
  const std::size_t mark = r.mark();
  r.reserve(0, a0, p0);
  EXPECT_TRUE(r.collides(a1, p1));
  r.undo(mark);
  EXPECT_FALSE(r.collides(a1, p1));
}

TEST(PibtHorizonReservation, AllowPermitsFollowingButNotSwapping) {
  auto grid = inline_map("......");
  MotionModel m(*grid, model(FollowerMode::kAllow));
  HorizonReservation r(m, 1);
  r.reserve(0, at(*grid, 1, 0, 0, 1), std::vector<AgentState>{at(*grid, 2, 0, 0, 1)});
  EXPECT_FALSE(r.collides(at(*grid, 0, 0, 0, 1), std::vector<AgentState>{at(*grid, 1, 0, 0, 1)}));
  // Entering the cell that agent 0 enters is a collision.
  EXPECT_TRUE(r.collides(at(*grid, 3, 0, 4, 1), std::vector<AgentState>{at(*grid, 2, 0, 4, 1)}));
  r.clear();
  // Swap: 1 -> 2 and 2 -> 1.
  r.reserve(0, at(*grid, 1, 0, 0, 1), std::vector<AgentState>{at(*grid, 2, 0, 0, 1)});
  EXPECT_TRUE(r.collides(at(*grid, 2, 0, 4, 1), std::vector<AgentState>{at(*grid, 1, 0, 4, 1)}));
}

// The L configurations of one generator call are legal and collision-free.
// Returns the number of the 30 calls that failed (only a push limit makes a
// call fail here; the caller asserts how many may).
int check_generator_output(FollowerMode mode, bool prune, int horizon, int agents = 60,
                           int free_pass_after = PibtParams{}.free_pass_after, bool division_sort = true,
                           int push_limit = PibtParams{}.push_limit, bool best_first = true) {
  auto grid = shared_map("random-32-32-20");
  Instance instance = generate_instance(grid, agents, model(mode), 7);
  DistanceTables dist(instance);
  PibtParams params;
  params.prune = prune;
  params.horizon = horizon;
  params.free_pass_after = free_pass_after;
  params.division_sort = division_sort;
  params.push_limit = push_limit;
  params.best_first = best_first;
  pibt::Generator gen(instance, dist, params, 1);
  const MotionModel& m = *instance.model;
  std::vector<float> priorities = pibt::initial_priorities(instance, dist);
  Config q = instance.starts;
  std::vector<Config> out;
  int failures = 0;
  for (int step = 0; step < 30; ++step) {
    if (!gen.generate(q, pibt::priority_order(priorities), {}, out, Deadline())) {
      ++failures;  // the next call draws other tie-breaks from the same configuration
      continue;
    }
    EXPECT_EQ(out.size(), static_cast<std::size_t>(horizon));
    Config prev = q;
    for (const Config& next : out) {
      for (int i = 0; i < instance.num_agents(); ++i) {
        const auto succ = m.successors(prev[i]);
        EXPECT_NE(std::find(succ.begin(), succ.end(), next[i]), succ.end()) << "agent " << i;
        for (int j = i + 1; j < instance.num_agents(); ++j) {
          EXPECT_FALSE(step_collides(m, prev[i], next[i], prev[j], next[j])) << i << " vs " << j;
        }
        if (::testing::Test::HasFailure()) return failures;
      }
      prev = next;
    }
    q = out[0];
    pibt::update_priorities(q, instance.goals, priorities);
  }
  return failures;
}

TEST(PibtGenerator, OutputIsCollisionFreeForbid) { EXPECT_EQ(check_generator_output(FollowerMode::kForbid, true, 6), 0); }
TEST(PibtGenerator, OutputIsCollisionFreeAllow) { EXPECT_EQ(check_generator_output(FollowerMode::kAllow, true, 6), 0); }
// The same with the ranked full set instead of best-first candidates.
TEST(PibtGenerator, OutputIsCollisionFreeWithTheFullSet) {
  constexpr int kFreePass = PibtParams{}.free_pass_after;
  constexpr int kPushLimit = PibtParams{}.push_limit;
  EXPECT_EQ(check_generator_output(FollowerMode::kForbid, true, 6, 60, kFreePass, true, kPushLimit, false), 0);
  EXPECT_EQ(check_generator_output(FollowerMode::kAllow, true, 6, 60, kFreePass, true, kPushLimit, false), 0);
}
TEST(PibtGenerator, OutputIsCollisionFreeWithoutPruning) {
  EXPECT_EQ(check_generator_output(FollowerMode::kForbid, false, 4), 0);
}
// Dense (250 agents on 819 free cells: many calls fail), with the pass over
// the candidate tree after every rejected candidate, and without it.
TEST(PibtGenerator, OutputIsCollisionFreeWithTheFreePassAfterEachRejection) {
  EXPECT_EQ(check_generator_output(FollowerMode::kForbid, true, 6, 250, 1, true, PibtParams{}.push_limit, false), 0);
  EXPECT_EQ(check_generator_output(FollowerMode::kForbid, true, 6, 250, 1), 0);  // best-first: no free pass
  EXPECT_EQ(check_generator_output(FollowerMode::kForbid, false, 4, 250, 1), 0);
  EXPECT_EQ(check_generator_output(FollowerMode::kForbid, true, 4, 250, 1, /*division_sort=*/false), 0);
}
TEST(PibtGenerator, OutputIsCollisionFreeWithoutTheFreePass) {
  EXPECT_EQ(check_generator_output(FollowerMode::kForbid, true, 6, 250, 0, true, PibtParams{}.push_limit, false), 0);
}
// Dense, with the push limit of nested calls at 1 and 2: every configuration
// it gives is legal and collision-free. A call can now fail (a nested call
// whose every candidate pushes too much cannot clear its caller's default
// path; LaCAM then tries other constraints), but most succeed.
TEST(PibtGenerator, OutputIsCollisionFreeWithThePushLimit) {
  for (const int limit : {1, 2}) {
    const int failures = check_generator_output(FollowerMode::kForbid, true, 6, 250, PibtParams{}.free_pass_after,
                                                true, limit);
    EXPECT_LE(failures, 10) << "push limit " << limit;
  }
  EXPECT_LE(check_generator_output(FollowerMode::kAllow, true, 6, 60, PibtParams{}.free_pass_after, true, 1), 10);
}

// Best-first calls are used where tables are exact, and the generator goes
// back to the full set once its PIBT calls per top-level call pass the
// switch ratio: at once with ratio 1 (any nested call), never with a huge one.
TEST(PibtGenerator, BestFirstSwitchesToTheFullSetOnDeepInheritance) {
  auto grid = shared_map("random-32-32-20");
  Instance instance = generate_instance(grid, 250, model(), 7);
  DistanceTables dist(instance);
  const auto run = [&](double ratio) {
    PibtParams params;
    params.best_first_switch_ratio = ratio;
    params.best_first_switch_after = 0;
    pibt::Generator gen(instance, dist, params, 1);
    std::vector<float> priorities = pibt::initial_priorities(instance, dist);
    std::vector<Config> out;
    for (int step = 0; step < 10; ++step) gen.generate(instance.starts, pibt::priority_order(priorities), {}, out, Deadline());
    return gen.stats();
  };
  const pibt::GeneratorStats eager = run(1.0);
  EXPECT_GT(eager.pibt_calls, eager.top_level_calls) << "no nested call: the test checks nothing";
  EXPECT_GE(eager.best_first_switched_at, 1);
  EXPECT_GT(eager.best_first_calls, 0);
  EXPECT_LT(eager.best_first_calls, eager.pibt_calls);
  const pibt::GeneratorStats never = run(1e9);
  EXPECT_EQ(never.best_first_switched_at, -1);
  EXPECT_EQ(never.best_first_calls, never.pibt_calls);
}

TEST(PibtParams, PushLimitAutoIsTwoUnderLacamAndNoneElsewhere) {
  PibtParams params;
  EXPECT_EQ(params.push_limit, -1);
  EXPECT_EQ(push_limit_for(params, true).push_limit, 2);
  EXPECT_EQ(push_limit_for(params, false).push_limit, 0);
  params.push_limit = 5;
  EXPECT_EQ(push_limit_for(params, true).push_limit, 5);
  EXPECT_EQ(push_limit_for(params, false).push_limit, 5);
}

TEST(PibtGenerator, ConstraintFixesFirstState) {
  auto grid = inline_map(".....\n.....");
  Instance instance = make_instance(grid, model(), {at(*grid, 0, 0, 0), at(*grid, 4, 1, 4)},
                                    {at(*grid, 4, 0, 0), at(*grid, 0, 1, 4)});
  DistanceTables dist(instance);
  pibt::Generator gen(instance, dist, PibtParams{}, 3);
  std::vector<Config> out;
  const pibt::Constraint c{0, at(*grid, 0, 0, 1)};  // rotate instead of accelerating
  ASSERT_TRUE(gen.generate(instance.starts, std::vector<int>{0, 1}, std::span(&c, 1), out, Deadline()));
  EXPECT_EQ(out[0][0], c.first);
  // A first state that is no successor cannot be satisfied.
  const pibt::Constraint bad{0, at(*grid, 2, 0, 0)};
  EXPECT_FALSE(gen.generate(instance.starts, std::vector<int>{0, 1}, std::span(&bad, 1), out, Deadline()));
}

TEST(Pibt, SolvesSharedMapsInBothFollowerModes) {
  const std::vector<std::pair<std::string, int>> cases = {
      {"empty-32-32", 40}, {"random-32-32-20", 30}, {"room-32-32-4", 15}, {"warehouse-10-20-10-2-2", 40}};
  for (FollowerMode mode : {FollowerMode::kForbid, FollowerMode::kAllow}) {
    for (const auto& [map, n] : cases) {
      SCOPED_TRACE(map + " follower=" + to_string(mode));
      Instance instance = generate_instance(shared_map(map), n, model(mode), 1);
      expect_valid(instance, pibt::solve(instance, options(1)));
    }
  }
}

TEST(Pibt, ClassicVariantSolvesAnEasyInstance) {
  Instance instance = generate_instance(shared_map("empty-32-32"), 3, model(), 2);
  SolveOptions o = options(2);
  o.params.pibt.variant = PibtVariant::kClassic;
  const Result r = pibt::solve(instance, o);
  expect_valid(instance, r);
  EXPECT_EQ(*r.stats.find("horizon"), "1");
}

TEST(Pibt, OptionsWithoutPruningOrDivisionSortStillSolve) {
  Instance instance = generate_instance(shared_map("random-32-32-20"), 20, model(), 4);
  SolveOptions o = options(4);
  o.params.pibt.prune = false;
  o.params.pibt.division_sort = false;
  o.params.pibt.horizon = 4;
  expect_valid(instance, pibt::solve(instance, o));
}

TEST(Pibt, SameSeedSamePlan) {
  // An instance that rolling-horizon PIBT solves: it is incomplete (24-26 of
  // the 30 instances of seeds 1-30 here), and which ones it misses changes
  // with its random stream (seed 5 stopped solving when the generator began
  // reserving resting agents at their goals without drawing for them).
  Instance instance = generate_instance(shared_map("random-32-32-20"), 30, model(), 6);
  const Result a = pibt::solve(instance, options(6));
  const Result b = pibt::solve(instance, options(6));
  ASSERT_EQ(a.status, SolveStatus::kSolved);
  EXPECT_EQ(a.plan, b.plan);
}

TEST(Pibt, StartEqualsGoalGivesOneConfiguration) {
  auto grid = inline_map("...");
  Instance instance = make_instance(grid, model(), {at(*grid, 0, 0)}, {at(*grid, 0, 0)});
  const Result r = pibt::solve(instance, options(0));
  ASSERT_EQ(r.status, SolveStatus::kSolved);
  EXPECT_EQ(r.plan.size(), 1u);
}

TEST(Pibt, TimesOutOnTheDeadline) {
  auto grid = inline_map("...");
  // Two agents that must swap in a 1x3 corridor: PIBT never gets there.
  Instance instance = make_instance(grid, model(), {at(*grid, 0, 0), at(*grid, 2, 0, 4)},
                                    {at(*grid, 2, 0), at(*grid, 0, 0, 4)});
  const Result r = pibt::solve(instance, options(0, 200));
  EXPECT_NE(r.status, SolveStatus::kSolved);
  EXPECT_TRUE(r.plan.empty());
}

}  // namespace
}  // namespace mawpf
