// Refiner::merge and the second refiner (lacam --anytime on two threads).
#include <gtest/gtest.h>

#include "mawpf/validate/validator.hpp"
#include "refiner_fixtures.hpp"
#include "solvers/lacam/refiner.hpp"
#include "solvers/lacam/second_refiner.hpp"

namespace mawpf {
namespace {

using testing::crowded;
using testing::plan_soc;
using testing::Solved;

void expect_valid_plan(const Instance& instance, const std::vector<Config>& plan) {
  const ValidationReport report = validate_plan(instance, plan);
  EXPECT_TRUE(report.valid()) << report.violation->message;
}

// Two refiners improve copies of one plan with different seeds; merging one's
// plan into the other's gives a valid plan no worse than the base, and
// merging into the untouched first plan takes back a gain of the other's.
TEST(RefinerMerge, MergedPlanIsValidAndNoWorse) {
  const Solved s = crowded();
  const Deadline deadline(60000);
  const LacamParams params;
  DistanceTables tables_a(s.instance), tables_b(s.instance);
  lacam::Refiner a(s.instance, tables_a, params, 1), b(s.instance, tables_b, params, 2);
  a.load(s.first);
  b.load(s.first);
  for (int k = 0; k < 300; ++k) b.step(deadline);
  ASSERT_LT(b.soc(), plan_soc(s.instance, s.first));

  const long long gain_into_first = a.merge(b.plan());
  EXPECT_GT(gain_into_first, 0);
  EXPECT_EQ(a.soc(), plan_soc(s.instance, s.first) - gain_into_first);
  EXPECT_EQ(plan_soc(s.instance, a.plan()), a.soc());
  expect_valid_plan(s.instance, a.plan());

  for (int k = 0; k < 300; ++k) a.step(deadline);
  for (int k = 0; k < 300; ++k) b.step(deadline);
  const long long a_before = a.soc();
  a.merge(b.plan());
  EXPECT_LE(a.soc(), a_before);
  EXPECT_EQ(plan_soc(s.instance, a.plan()), a.soc());
  expect_valid_plan(s.instance, a.plan());
}

// Merging a plan into itself changes nothing.
TEST(RefinerMerge, SamePlanGainsNothing) {
  const Solved s = crowded();
  DistanceTables tables(s.instance);
  lacam::Refiner a(s.instance, tables, LacamParams{}, 1);
  a.load(s.first);
  EXPECT_EQ(a.merge(s.first), 0);
  EXPECT_EQ(plan_soc(s.instance, a.plan()), plan_soc(s.instance, s.first));
}

// The second refiner runs in epochs on its own thread and reports its plan.
TEST(RefinerMerge, SecondRefinerEpochs) {
  const Solved s = crowded();
  DistanceTables tables(s.instance);
  lacam::SecondRefiner second(s.instance, LacamParams{}, 5, tables.start_distances());
  second.adopt(s.first);
  const Deadline deadline(60000);
  // Epochs until the refiner exists and has iterated (the first epochs build
  // its tables; on a slow or instrumented machine that takes several).
  for (int epoch = 0; epoch < 400; ++epoch) {
    second.start(deadline.sooner(100));
    second.join();
    if (second.ready() && second.refiner()->iterations() > 0) break;
  }
  ASSERT_TRUE(second.ready());
  EXPECT_FALSE(second.failed());
  EXPECT_LE(second.soc(), plan_soc(s.instance, s.first));
  expect_valid_plan(s.instance, second.plan());
  EXPECT_GT(second.refiner()->iterations(), 0);
}

}  // namespace
}  // namespace mawpf

namespace mawpf {
namespace {

// The second refiner's pacing (LacamParams::refine_busy_share): a share of 1
// is never reached by one thread (its CPU time is at most its wall time), so
// every paired epoch is followed by a pause; a share of 0 never pauses. The
// plan is valid either way.
TEST(RefinerMerge, SecondRefinerPausesWhenNoCoreIsFree) {
  // Small enough for a quick first plan under ThreadSanitizer too, and with
  // delayed agents left for the refiners after it.
  const Instance instance =
      generate_instance(testing::shared_map("random-32-32-20"), 30, ModelParams{}, 3);
  for (const double share : {1.0, 0.0}) {
    SCOPED_TRACE(share);
    SolveOptions o = testing::solve_options(5, 2000);
    o.threads = 2;
    o.params.lacam.anytime = true;
    o.params.lacam.anytime_mode = AnytimeMode::kRefine;
    o.params.lacam.refine_epoch_ms = 50;
    o.params.lacam.refine_busy_share = share;
    o.params.lacam.refine_pause_epochs = 3;
    const Result r = lacam::solve(instance, o);
    testing::expect_solved_and_valid(instance, r);
    const long long paused = testing::stat(r, "refine2_paused_epochs");
    if (share > 0) {
      EXPECT_GT(paused, 0);
    } else {
      EXPECT_EQ(paused, 0);
    }
  }
}

}  // namespace
}  // namespace mawpf
