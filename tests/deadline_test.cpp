// The deadline's output reserve (SPEC 7): anytime solvers stop early by the
// time their best plan takes to validate, format and write.
#include "mawpf/util/deadline.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mawpf/io/scenario.hpp"
#include "mawpf/solvers/registry.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

// The plan sizes reported so far: (reserve - base) / per-state cost.
double reserved_states(const Deadline& d) {
  return (d.reserve_ms() - Deadline::kReserveBaseMs) / Deadline::kReserveMsPerState;
}

TEST(Deadline, ReservingWithoutASlotChangesNothing) {
  const Deadline plain(60'000);
  plain.reserve_for_plan(std::size_t{1} << 40);  // would be far past the limit
  EXPECT_EQ(plain.reserve_ms(), 0.0);
  EXPECT_FALSE(plain.expired());
  EXPECT_GT(plain.remaining_ms(), 59'000);
}

TEST(Deadline, TheReserveEndsTheRunEarlyForEveryCopy) {
  const Deadline run = Deadline(60'000).with_output_reserve();
  const Deadline copy = run;
  const Deadline phase = run.sooner(30'000);
  EXPECT_FALSE(run.expired());
  run.reserve_for_plan(1000);
  EXPECT_DOUBLE_EQ(copy.reserve_ms(),
                   Deadline::kReserveBaseMs + 1000 * Deadline::kReserveMsPerState);
  EXPECT_LT(copy.remaining_ms(), 60'000 - Deadline::kReserveBaseMs);
  EXPECT_GT(phase.remaining_ms(), 29'000);  // a phase ending well before the reserve keeps its end
  EXPECT_LE(phase.remaining_ms(), 30'000);
  run.reserve_for_plan(std::size_t{1} << 40);  // a plan that cannot be written in time
  EXPECT_TRUE(copy.expired());
  EXPECT_TRUE(phase.expired());
  EXPECT_LT(copy.remaining_ms(), 0);
  EXPECT_FALSE(copy.memory_exceeded());
}

// Parallel searches each reserve for their deepest node: the largest
// reserve stays, whichever thread wrote last; the winner's exact one replaces it.
TEST(Deadline, ReserveAtLeastKeepsTheLargest) {
  const Deadline run = Deadline(60'000).with_output_reserve();
  const Deadline other_lane = run;
  run.reserve_at_least_for_plan(5000);
  other_lane.reserve_at_least_for_plan(3000);
  EXPECT_NEAR(reserved_states(run), 5000, 1e-6);
  other_lane.reserve_at_least_for_plan(8000);
  EXPECT_NEAR(reserved_states(run), 8000, 1e-6);
  run.reserve_for_plan(4000);  // the winner's plan
  EXPECT_NEAR(reserved_states(other_lane), 4000, 1e-6);
  const Deadline plain(60'000);
  plain.reserve_at_least_for_plan(1000);
  EXPECT_EQ(plain.reserve_ms(), 0.0);
}

// Anytime LaCAM and LNS2 refinement report their best plan's size: a whole
// number of configurations of all agents.
TEST(Deadline, AnytimeSolversReserveForTheirBestPlan) {
  const Instance instance =
      generate_instance(testing::shared_map("random-32-32-20"), 40, ModelParams{}, 3);
  for (const std::string solver : {"lacam", "lns2"}) {
    SCOPED_TRACE(solver);
    SolveOptions o = testing::solve_options(3, 60'000);
    o.deadline = o.deadline.with_output_reserve();
    o.params.lacam.anytime = true;
    o.params.lacam.anytime_iterations = 50;
    o.params.lns2.refine = true;
    o.params.lns2.max_iterations = 200;
    const Result r = solve(solver, instance, o);
    testing::expect_solved_and_valid(instance, r);
    const double configs = reserved_states(o.deadline) / instance.num_agents();
    EXPECT_GE(configs, 2.0);
    EXPECT_NEAR(configs, std::round(configs), 1e-6);
    EXPECT_LE(configs, 4.0 * static_cast<double>(r.plan.size()));
  }
}

}  // namespace
}  // namespace mawpf
