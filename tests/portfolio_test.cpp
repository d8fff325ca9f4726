// The race of LaCAM and LNS2 for the first solution (lacam --anytime, portfolio.hpp).
#include "solvers/lacam/portfolio.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

#include "mawpf/io/scenario.hpp"
#include "mawpf/solvers/lacam.hpp"
#include "mawpf/validate/validator.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

using testing::stat;

Instance narrow_warehouse(int agents, std::uint64_t seed) {
  return generate_instance(testing::shared_map("warehouse-10-20-10-2-1"), agents, ModelParams{},
                           seed);
}

SolveOptions racing_options(double limit_ms) {
  SolveOptions o = testing::solve_options(3, limit_ms);
  o.threads = 2;
  o.params.lacam.anytime = true;
  return o;
}

std::string text_stat(const Result& r, const std::string& key) {
  const std::string* value = r.stats.find(key);
  return value == nullptr ? std::string("(none)") : *value;
}

// A Deadline copy made cancellable expires on cancel(), in every copy of it,
// and leaves the deadline it was made from alone.
TEST(Portfolio, CancelledDeadlineExpires) {
  const Deadline base(60000);
  const Deadline racing = base.cancellable();
  const Deadline copy = racing;
  EXPECT_FALSE(copy.expired());
  racing.cancel();
  EXPECT_TRUE(copy.expired());
  EXPECT_TRUE(racing.sooner(1000).expired());
  EXPECT_FALSE(base.expired());
  base.cancel();  // not cancellable: no effect
  EXPECT_FALSE(base.expired());
}

// When LaCAM never claims, LNS2's plan wins: it is a valid solution of the
// instance, and the race says so in its stats.
TEST(Portfolio, LnsPlanWinsWhenLacamHasNone) {
  const Instance instance = narrow_warehouse(30, 2);
  const SolveOptions options = racing_options(60000);
  lacam::FirstPlanRace race(options);
  std::vector<Config> plan;
  const Result r = race.run(instance, [&] {
    while (!race.lns2_won() && !options.deadline.expired()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    Result out;
    if (!race.lns2_won()) return out;
    EXPECT_FALSE(race.claim_for_lacam());  // too late
    out.plan = race.take_lns2_plan();
    out.status = SolveStatus::kSolved;
    return out;
  });
  testing::expect_solved_and_valid(instance, r);
  EXPECT_EQ(text_stat(r, "first_solver"), "lns2");
  EXPECT_EQ(text_stat(r, "portfolio"), "lacam+lns2");
  EXPECT_GE(stat(r, "lns2_first_ms"), 0);
}

// A claim by LaCAM stops LNS2 at once: the race returns long before the
// deadline, with LaCAM named first.
TEST(Portfolio, LacamClaimStopsLns) {
  const Instance instance =
      generate_instance(testing::shared_map("empty-32-32"), 300, ModelParams{}, 5);
  const SolveOptions options = racing_options(60000);
  lacam::FirstPlanRace race(options);
  const Result r = race.run(instance, [&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // LNS2 is planning by now
    Result out;
    out.status = race.claim_for_lacam() ? SolveStatus::kSolved : SolveStatus::kFailed;
    out.plan = {instance.starts};
    return out;
  });
  EXPECT_LT(options.deadline.elapsed_ms(), 30000);
  if (r.status == SolveStatus::kSolved) {
    EXPECT_EQ(text_stat(r, "first_solver"), "lacam");
  }
}

// End to end: lacam --anytime with two threads runs the race, and whichever
// plan came first, the refined result is valid and no worse than it. With one
// thread, or bounded by rounds (reproducible runs), there is no race.
TEST(Portfolio, AnytimeLacamRacesOnlyWhenTimedWithTwoThreads) {
  const Instance instance = narrow_warehouse(20, 4);
  const Result raced = lacam::solve(instance, racing_options(5000));
  testing::expect_solved_and_valid(instance, raced);
  EXPECT_EQ(text_stat(raced, "portfolio"), "lacam+lns2");
  const std::string first = text_stat(raced, "first_solver");
  EXPECT_TRUE(first == "lacam" || first == "lns2") << first;
  EXPECT_LE(testing::soc(instance, raced), stat(raced, "first_solution_soc"));

  SolveOptions one_thread = racing_options(3000);
  one_thread.threads = 1;
  EXPECT_FALSE(lacam::portfolio_applies(instance, one_thread));
  SolveOptions by_rounds = racing_options(60000);
  by_rounds.params.lacam.anytime_iterations = 20;
  EXPECT_FALSE(lacam::portfolio_applies(instance, by_rounds));
  const Result bounded = lacam::solve(instance, by_rounds);
  testing::expect_solved_and_valid(instance, bounded);
  EXPECT_EQ(bounded.stats.find("portfolio"), nullptr);
  SolveOptions star_only = racing_options(3000);
  star_only.params.lacam.anytime_mode = AnytimeMode::kStar;
  EXPECT_FALSE(lacam::portfolio_applies(instance, star_only));
  SolveOptions off = racing_options(3000);
  off.params.lacam.portfolio = false;
  EXPECT_FALSE(lacam::portfolio_applies(instance, off));
}

}  // namespace
}  // namespace mawpf
