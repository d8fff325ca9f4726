// LNS2: the soft space-time A*, the neighbourhoods and adaptive weights, and
// the solver end to end (every plan through the validator).
#include "mawpf/solvers/lns2.hpp"

#include <gtest/gtest.h>

#include <numeric>
#include <random>
#include <sstream>

#include "mawpf/cli/cli.hpp"
#include "solvers/lns2/collision_graph.hpp"
#include "mawpf/search/distance_table.hpp"
#include "solvers/lns2/lns_neighborhood.hpp"
#include "mawpf/solvers/pp.hpp"
#include "mawpf/search/reservation_table.hpp"
#include "mawpf/io/scenario.hpp"
#include "solvers/lns2/soft_astar.hpp"
#include "mawpf/search/space_time_astar.hpp"
#include "mawpf/validate/validator.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

using testing::at;

constexpr int kEast = 0, kWest = 4;

ModelParams model_params(FollowerMode follower = FollowerMode::kForbid) {
  ModelParams p;
  p.follower = follower;
  return p;
}

SolveOptions lns_options(double limit_ms, std::uint64_t seed = 1,
                         const std::string& neighborhood = "adaptive", bool refine = false) {
  SolveOptions o;
  o.deadline = Deadline(limit_ms);
  o.seed = seed;
  o.params.lns2.neighborhood = parse_lns2_neighborhood(neighborhood).value();
  o.params.lns2.refine = refine;
  return o;
}

Instance generated(const std::string& map, int agents, std::uint64_t seed,
                   FollowerMode follower = FollowerMode::kForbid) {
  return generate_instance(testing::shared_map(map), agents, model_params(follower), seed);
}

using testing::soc;
using testing::stat;

void expect_valid_solution(const Instance& instance, const Result& result) {
  ASSERT_EQ(result.status, SolveStatus::kSolved);
  const ValidationReport report = validate_plan(instance, result.plan);
  ASSERT_TRUE(report.valid()) << report.violation->message;
  DistanceTables tables(instance);
  EXPECT_GE(soc(instance, result), tables.lower_bound());
  EXPECT_EQ(stat(result, "final_collisions"), 0);
}

// Collisions of `path` against `table` as the soft search counts them.
int soft_cost(const ReservationTable& table, int agent, const Path& path) {
  int c = 0;
  for (std::size_t t = 0; t + 1 < path.size(); ++t) {
    c += table.count_conflicts(agent, static_cast<int>(t), path[t], path[t + 1]);
  }
  for (int t = static_cast<int>(path.size()) - 1; t <= table.max_time(); ++t) {
    c += table.count_conflicts(agent, t, path.back(), path.back());
  }
  return c;
}

TEST(Lns2SoftAStar, FreeTableGivesAShortestPath) {
  const auto grid = testing::inline_map("......\n.@@...\n...@..\n......");
  const Instance instance =
      make_instance(grid, model_params(), {at(*grid, 0, 0, kEast)}, {at(*grid, 5, 3, 2)});
  DistanceTables tables(instance);
  ReservationTable table(*instance.model);
  const auto r = soft_space_time_astar(*instance.model, tables.agent(0), table, 0,
                                       instance.starts[0], Deadline());
  ASSERT_EQ(r.status, AStarStatus::kFound);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(static_cast<int>(r.path.size()) - 1, tables.get(0, instance.starts[0]));
  EXPECT_EQ(r.path.front(), instance.starts[0]);
  EXPECT_EQ(r.path.back(), instance.goals[0]);
}

// Planned one by one against the same table, the soft search finds a
// collision-free path exactly when the hard one does, and of the same length.
TEST(Lns2SoftAStar, AgreesWithTheHardSearch) {
  for (FollowerMode mode : {FollowerMode::kForbid, FollowerMode::kAllow}) {
    const Instance instance = generated("random-32-32-20", 40, 5, mode);
    DistanceTables tables(instance);
    ReservationTable table(*instance.model);
    int with_collisions = 0;
    for (int a = 0; a < instance.num_agents(); ++a) {
      const auto hard = space_time_astar(*instance.model, tables.agent(a), table, a,
                                         instance.starts[a], Deadline());
      const auto soft = soft_space_time_astar(*instance.model, tables.agent(a), table, a,
                                              instance.starts[a], Deadline());
      ASSERT_EQ(soft.status, AStarStatus::kFound);
      EXPECT_EQ(soft.collisions, soft_cost(table, a, soft.path)) << "agent " << a;
      if (hard.status == AStarStatus::kFound) {
        EXPECT_EQ(soft.collisions, 0) << "agent " << a;
        EXPECT_EQ(soft.path.size(), hard.path.size()) << "agent " << a;
      } else {
        EXPECT_GT(soft.collisions, 0) << "agent " << a;
        ++with_collisions;
      }
      table.reserve_path(a, hard.status == AStarStatus::kFound ? hard.path : soft.path);
    }
    EXPECT_LT(with_collisions, instance.num_agents());
  }
}

TEST(Lns2SoftAStar, CollidesWhenItMustAndRespectsTheArrivalBound) {
  // A one-row corridor: agent 0 drives east end to end, agent 1 must go west.
  const auto grid = testing::inline_map("........");
  const Instance instance =
      make_instance(grid, model_params(), {at(*grid, 0, 0, kEast), at(*grid, 7, 0, kWest)},
                    {at(*grid, 7, 0, kEast), at(*grid, 0, 0, kWest)});
  DistanceTables tables(instance);
  ReservationTable table(*instance.model);
  const auto first = soft_space_time_astar(*instance.model, tables.agent(0), table, 0,
                                           instance.starts[0], Deadline());
  ASSERT_EQ(first.status, AStarStatus::kFound);
  table.reserve_path(0, first.path);
  SoftAStarLimits limits;
  limits.max_arrival = tables.get(1, instance.starts[1]) + 2;
  const auto r = soft_space_time_astar(*instance.model, tables.agent(1), table, 1,
                                       instance.starts[1], Deadline(), limits);
  ASSERT_EQ(r.status, AStarStatus::kFound);
  EXPECT_GT(r.collisions, 0);
  EXPECT_EQ(r.collisions, soft_cost(table, 1, r.path));
  EXPECT_LE(static_cast<int>(r.path.size()) - 1, limits.max_arrival);
  EXPECT_GE(first_collision(*instance.model, first.path, r.path), 0);
}

TEST(Lns2SoftAStar, EndsAtAGoalCrossedLaterOnlyAtTheCostOfThoseCrossings) {
  // Agent 0 passes agent 1's goal cell (3,0) late; agent 1 could wait, but
  // the arrival bound forbids it: it ends there and pays for the crossing.
  const auto grid = testing::inline_map("........\n........");
  Path late = {at(*grid, 0, 0, kEast)};
  for (int k = 0; k < 12; ++k) late.push_back(late.back());
  late.push_back(at(*grid, 0, 0, kEast, 1));
  for (int x = 1; x <= 6; ++x) late.push_back(at(*grid, x, 0, kEast, 1));
  late.push_back(at(*grid, 7, 0, kEast, 0));
  const Instance instance = make_instance(grid, model_params(), {late.front(), at(*grid, 3, 1, 2)},
                                          {late.back(), at(*grid, 3, 0, 2)});
  DistanceTables tables(instance);
  ReservationTable table(*instance.model);
  table.reserve_path(0, late);
  SoftAStarLimits tight;
  tight.max_arrival = tables.get(1, instance.starts[1]) + 1;
  const auto r = soft_space_time_astar(*instance.model, tables.agent(1), table, 1,
                                       instance.starts[1], Deadline(), tight);
  ASSERT_EQ(r.status, AStarStatus::kFound);
  EXPECT_GT(r.collisions, 0);
  EXPECT_EQ(r.collisions, soft_cost(table, 1, r.path));
  const auto free = soft_space_time_astar(*instance.model, tables.agent(1), table, 1,
                                          instance.starts[1], Deadline());
  ASSERT_EQ(free.status, AStarStatus::kFound);
  EXPECT_EQ(free.collisions, 0);  // unbounded: it waits until the crossing is over
  EXPECT_LT(first_collision(*instance.model, late, free.path), 0);
}

// After tightening, the two-stage search is the tight-bound search; with a
// budget it never reaches, it is the unbounded one.
TEST(Lns2SoftAStar, TwoStageBoundMatchesTheSingleBounds) {
  const Instance instance = generated("random-32-32-20", 60, 8);
  DistanceTables tables(instance);
  ReservationTable table(*instance.model);
  int differ = 0;
  for (int a = 0; a < instance.num_agents(); ++a) {
    const int tight = tables.get(a, instance.starts[a]) + 3;
    auto run = [&](int max_arrival, int tight_arrival, std::int64_t after) {
      SoftAStarLimits limits;
      limits.max_arrival = max_arrival;
      limits.tight_arrival = tight_arrival;
      limits.tighten_after = after;
      return soft_space_time_astar(*instance.model, tables.agent(a), table, a, instance.starts[a],
                                   Deadline(), limits);
    };
    const auto bounded = run(tight, -1, 0), unbounded = run(-1, -1, 0);
    const auto early = run(-1, tight, 1), never = run(-1, tight, std::int64_t{1} << 40);
    EXPECT_EQ(early.path, bounded.path) << "agent " << a;
    EXPECT_EQ(early.collisions, bounded.collisions);
    EXPECT_EQ(never.path, unbounded.path) << "agent " << a;
    differ += bounded.collisions != unbounded.collisions;
    table.reserve_path(a, unbounded.path);
  }
  EXPECT_GT(differ, 0);  // the tight bound mattered somewhere
}

TEST(Lns2SoftAStar, ExpiredDeadlineIsATimeout) {
  const Instance instance = generated("random-32-32-20", 2, 1);
  DistanceTables tables(instance);
  ReservationTable table(*instance.model);
  const auto r = soft_space_time_astar(*instance.model, tables.agent(0), table, 0,
                                       instance.starts[0], Deadline(0));
  EXPECT_EQ(r.status, AStarStatus::kTimeout);
}

TEST(Lns2Neighborhood, ShapesOfTheThreeHeuristics) {
  const Instance instance = generated("random-32-32-20", 60, 2);
  DistanceTables tables(instance);
  ReservationTable table(*instance.model);
  PathPool pool(*instance.model, instance.num_agents());
  for (int a = 0; a < instance.num_agents();
       ++a) {  // shortest paths, ignoring each other: many collisions
    const auto r = soft_space_time_astar(*instance.model, tables.agent(a), table, a,
                                         instance.starts[a], Deadline());
    pool.set_path(a, r.path);
  }
  const CollisionGraph graph = pool.build_graph();
  ASSERT_GT(graph.num_pairs(), 0);
  std::mt19937_64 rng(9);
  const NeighborhoodContext ctx{*instance.model, pool, graph, rng, 8};
  auto well_formed = [](const std::vector<int>& n) {
    return std::is_sorted(n.begin(), n.end()) &&
           std::adjacent_find(n.begin(), n.end()) == n.end() && n.size() <= 8 && !n.empty();
  };
  const int seed = graph.colliding_agents().front();
  for (int trial = 0; trial < 20; ++trial) {
    const auto c = collision_neighborhood(ctx, nullptr);
    EXPECT_TRUE(well_formed(c));
    EXPECT_TRUE(std::any_of(c.begin(), c.end(), [&](int a) { return graph.degree(a) > 0; }));
    const auto w = random_walk_neighborhood(ctx, seed, nullptr);
    EXPECT_TRUE(well_formed(w));
    EXPECT_TRUE(std::binary_search(w.begin(), w.end(), seed));
    const auto r = random_neighborhood(ctx, seed);
    EXPECT_TRUE(well_formed(r));
    EXPECT_EQ(r.size(), 8u);
    EXPECT_TRUE(std::binary_search(r.begin(), r.end(), seed));
  }
}

TEST(Lns2Neighborhood, AdaptiveWeightsFollowTheLns2Update) {
  AdaptiveSelector s({NeighborhoodKind::kCollision, NeighborhoodKind::kRandom}, 0.01, 0.01);
  std::mt19937_64 rng(1);
  const NeighborhoodKind k = s.choose(rng);
  s.update(4.0, 8);  // gain 4 with 8 agents
  const std::size_t i = k == NeighborhoodKind::kCollision ? 0 : 1;
  EXPECT_DOUBLE_EQ(s.weights()[i], 0.01 * 4.0 / 8 + 0.99 * 1.0);
  EXPECT_DOUBLE_EQ(s.weights()[1 - i], 1.0);
  s.update(0.0, 8);
  EXPECT_DOUBLE_EQ(s.weights()[i], 0.99 * (0.01 * 4.0 / 8 + 0.99));
  EXPECT_EQ(parse_lns2_neighborhood("randomwalk"), Lns2Neighborhood::kRandomWalk);
  EXPECT_EQ(parse_lns2_neighborhood("adaptive"), Lns2Neighborhood::kAdaptive);
  EXPECT_FALSE(parse_lns2_neighborhood("bogus").has_value());
  EXPECT_EQ(to_string(Lns2Neighborhood::kRandomWalk), "randomwalk");
  EXPECT_EQ(repair_kinds(Lns2Neighborhood::kAdaptive).size(), 3u);
  EXPECT_EQ(refine_kinds(Lns2Neighborhood::kCollision).size(), 2u);
}

TEST(Lns2, SolvesSharedMapsInBothFollowerModes) {
  const std::vector<std::pair<std::string, int>> cases = {{"random-32-32-20", 40},
                                                          {"room-32-32-4", 25},
                                                          {"warehouse-10-20-10-2-1", 30},
                                                          {"empty-32-32", 50}};
  for (FollowerMode mode : {FollowerMode::kForbid, FollowerMode::kAllow}) {
    for (const auto& [map, agents] : cases) {
      SCOPED_TRACE(map + " follower=" + to_string(mode));
      const Instance instance = generated(map, agents, 3, mode);
      const Result result = lns2::solve(instance, lns_options(60000));
      expect_valid_solution(instance, result);
      EXPECT_GE(stat(result, "initial_collisions"), 0);
      EXPECT_GE(stat(result, "lns_iterations"), 0);
      EXPECT_NE(result.stats.find("collisions_over_time"), nullptr);
    }
  }
}

// PP (default order) fails on some of these instances; LNS2 repairs them.
TEST(Lns2, RepairsAnInstanceThatPpFails) {
  int repaired = 0;
  for (std::uint64_t seed = 1; seed <= 20 && repaired < 2; ++seed) {
    const Instance instance = generated("random-32-32-20", 50, seed);
    SolveOptions pp_options;
    pp_options.deadline = Deadline(60000);
    if (pp::solve(instance, pp_options).status == SolveStatus::kSolved) continue;
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Result result = lns2::solve(instance, lns_options(60000, seed));
    expect_valid_solution(instance, result);
    EXPECT_GT(stat(result, "initial_collisions"), 0);
    ++repaired;
  }
  EXPECT_EQ(repaired, 2);
}

TEST(Lns2, SameSeedSamePlan) {
  const Instance instance = generated("random-32-32-20", 60, 4);
  const Result a = lns2::solve(instance, lns_options(60000, 11));
  const Result b = lns2::solve(instance, lns_options(60000, 11));
  expect_valid_solution(instance, a);
  EXPECT_EQ(a.plan, b.plan);
  EXPECT_EQ(stat(a, "lns_iterations"), stat(b, "lns_iterations"));
  EXPECT_EQ(stat(a, "initial_collisions"), stat(b, "initial_collisions"));
}

TEST(Lns2, EachNeighborhoodRepairs) {
  // The first instance whose initial soft PP leaves collisions (the initial
  // solution does not depend on the neighbourhood heuristic).
  std::uint64_t seed = 1;
  while (seed < 20 && stat(lns2::solve(generated("random-32-32-20", 80, seed), lns_options(60000)),
                           "initial_collisions") == 0) {
    ++seed;
  }
  const Instance instance = generated("random-32-32-20", 80, seed);
  for (const std::string kind : {"collision", "randomwalk", "random"}) {
    SCOPED_TRACE(kind + " seed " + std::to_string(seed));
    const Result result = lns2::solve(instance, lns_options(60000, 1, kind));
    expect_valid_solution(instance, result);
    EXPECT_GT(stat(result, "initial_collisions"), 0);  // there was something to repair
    EXPECT_GT(stat(result, "lns_iterations"), 0);
  }
}

// Refinement starts from the same first solution (same seed, same repair) and
// accepts no neighbourhood that raises SoC, so it can only be as good or better.
TEST(Lns2, RefineNeverWorsensSoc) {
  for (FollowerMode mode : {FollowerMode::kForbid, FollowerMode::kAllow}) {
    const Instance instance = generated("random-32-32-20", 40, 6, mode);
    const Result plain = lns2::solve(instance, lns_options(60000, 2));
    expect_valid_solution(instance, plain);
    SolveOptions o = lns_options(60000, 2, "adaptive", true);
    o.params.lns2.max_iterations = static_cast<int>(stat(plain, "lns_iterations")) + 150;
    // Each run its own deadline, far beyond its iterations (one run took
    // over a minute under ThreadSanitizer at -j 2): a run cut short by the
    // clock would not be the one to compare.
    o.deadline = Deadline(600000);
    const Result refined = lns2::solve(instance, o);
    expect_valid_solution(instance, refined);
    EXPECT_EQ(stat(refined, "first_solution_soc"), soc(instance, plain));
    EXPECT_LE(soc(instance, refined), soc(instance, plain));
    EXPECT_GT(stat(refined, "refine_iterations"), 0);
    o.deadline = Deadline(600000);
    const Result again = lns2::solve(instance, o);  // a fixed iteration count is reproducible
    EXPECT_EQ(again.plan, refined.plan);
  }
}

TEST(Lns2, TimeLimitIsHonouredWithoutAPlan) {
  const Instance instance = generated("room-64-64-8", 250, 1);
  const Deadline clock;
  const Result result = lns2::solve(instance, lns_options(300));
  const double elapsed = clock.elapsed_ms();
  EXPECT_EQ(result.status, SolveStatus::kTimeout);
  EXPECT_TRUE(result.plan.empty());
  EXPECT_LT(elapsed, 300 + 60) << "the deadline is checked every 256 expansions";
}

using testing::CliRun;
constexpr auto run_cli = testing::run_cli;

TEST(Lns2, CommandLineFlags) {
  testing::TempDir dir;
  const std::string map = testing::maps_dir() + "/random-32-32-20.map";
  const std::string scen = dir.path("a.scen"), result = dir.path("r.txt");
  ASSERT_EQ(run_cli({"gen", "-m", map, "-N", "30", "--seed", "2", "-o", scen}).code, 0);
  const CliRun solve =
      run_cli({"solve", "-m", map, "-i", scen, "-N", "30", "--solver", "lns2", "--neighborhood",
               "collision", "--neighbor-size", "4", "--refine", "-t", "3", "-o", result});
  ASSERT_EQ(solve.code, 0) << solve.err;
  EXPECT_EQ(run_cli({"validate", "-m", map, result, "-i", scen}).code, 0);
  EXPECT_EQ(run_cli({"solve", "-m", map, "-i", scen, "-N", "30", "--solver", "lns2",
                     "--neighborhood", "bogus", "-o", result})
                .code,
            2);
  EXPECT_EQ(run_cli({"solve", "-m", map, "-i", scen, "-N", "30", "--solver", "pp", "--refine", "-o",
                     result})
                .code,
            2);
}

}  // namespace
}  // namespace mawpf
