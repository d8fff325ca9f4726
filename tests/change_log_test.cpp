// The refiners' shared plan: the change log, and two refiners that refine one
// plan through it (lacam --anytime --refine-shared, the default on two threads).
#include <gtest/gtest.h>

#include <thread>

#include "mawpf/validate/validator.hpp"
#include "refiner_fixtures.hpp"
#include "solvers/lacam/change_log.hpp"
#include "solvers/lacam/refiner.hpp"

namespace mawpf {
namespace {

lacam::PlanChange change_of(int agent) { return lacam::PlanChange{{agent}, {Path{}}}; }

std::vector<int> visit_all(lacam::ChangeLog& log, int reader) {
  std::vector<int> seen;
  log.catch_up(reader, [&](const lacam::PlanChange& c) { seen.push_back(c.agents[0]); });
  return seen;
}

// Each reader sees the other's changes once, in log order, and never its own.
TEST(ChangeLog, ReadersSeeTheOthersChangesInOrder) {
  lacam::ChangeLog log(2);
  const auto none = [](const lacam::PlanChange&) { FAIL() << "nothing new to see"; };
  EXPECT_TRUE(log.publish(0, none, [] { return true; }, change_of(10)));
  EXPECT_TRUE(log.publish(0, none, [] { return true; }, change_of(11)));
  std::vector<int> seen_by_1;
  const auto record = [&](const lacam::PlanChange& c) { seen_by_1.push_back(c.agents[0]); };
  // Reader 1 publishes after it has caught up with both.
  EXPECT_TRUE(log.publish(1, record, [&] { return seen_by_1.size() == 2; }, change_of(20)));
  EXPECT_EQ(seen_by_1, (std::vector<int>{10, 11}));
  EXPECT_EQ(visit_all(log, 0), (std::vector<int>{20}));
  EXPECT_TRUE(visit_all(log, 1).empty());
  EXPECT_EQ(log.size(), 3u);
}

// A change that no longer fits is not appended; the changes before it are
// still seen, and the log goes on.
TEST(ChangeLog, RejectedChangeIsNotAppended) {
  lacam::ChangeLog log(2);
  EXPECT_TRUE(log.publish(0, [](const lacam::PlanChange&) {}, [] { return true; }, change_of(1)));
  int seen = 0;
  EXPECT_FALSE(log.publish(1, [&](const lacam::PlanChange&) { ++seen; }, [] { return false; },
                           change_of(2)));
  EXPECT_EQ(seen, 1);
  EXPECT_TRUE(visit_all(log, 0).empty());
  EXPECT_EQ(log.size(), 1u);
}

using testing::crowded;
using testing::plan_soc;
using testing::Solved;

// Two refiners (seeds 1 and 2, no annealing: the current plan is always the
// best one) on copies of `s.first`, sharing one log as readers 0 and 1.
struct SharedPair {
  explicit SharedPair(const Solved& s)
      : tables_a(s.instance),
        tables_b(s.instance),
        a(s.instance, tables_a, no_anneal(), 1),
        b(s.instance, tables_b, no_anneal(), 2) {
    a.load(s.first);
    b.load(s.first);
    a.share(&log, 0);
    b.share(&log, 1);
  }
  static LacamParams no_anneal() {
    LacamParams params;
    params.refine_anneal = 0;
    return params;
  }
  DistanceTables tables_a, tables_b;
  lacam::Refiner a, b;
  lacam::ChangeLog log{2};
};

// Two refiners on one log, stepped in turn: after both caught up they hold
// the same plan, valid, cheaper than the first, and each one's SoC is its
// plan's. Without annealing the current plan is always the best one.
TEST(SharedRefiners, InTurnBothEndWithTheSameValidPlan) {
  const Solved s = crowded();
  const Deadline deadline(60000);
  SharedPair pair(s);
  lacam::Refiner &a = pair.a, &b = pair.b;
  a.set_seed_parity(0);
  b.set_seed_parity(1);
  for (int k = 0; k < 300; ++k) {
    a.step(deadline);
    b.step(deadline);
  }
  a.catch_up();
  b.catch_up();
  EXPECT_GT(a.synced_changes(), 0);
  EXPECT_GT(b.synced_changes(), 0);
  EXPECT_LT(a.soc(), plan_soc(s.instance, s.first));
  EXPECT_EQ(a.soc(), b.soc());
  EXPECT_EQ(a.plan(), b.plan());
  EXPECT_EQ(plan_soc(s.instance, a.plan()), a.soc());
  const ValidationReport report = validate_plan(s.instance, a.plan());
  EXPECT_TRUE(report.valid()) << report.violation->message;
}

// The same on two threads at once (ThreadSanitizer checks the log's locking):
// changes made at the same time are rebased or dropped, never both kept, so
// both plans stay valid. (A refiner whose gain was dropped may hold a best
// plan of its own, so the two best plans need not be the same.)
TEST(SharedRefiners, ConcurrentRefinersKeepOneValidPlan) {
  const Solved s = crowded();
  const Deadline deadline(60000);
  SharedPair pair(s);
  lacam::Refiner &a = pair.a, &b = pair.b;
  const auto refine = [&](lacam::Refiner& r) {
    for (int k = 0; k < 400 && !r.optimal(); ++k) r.step(deadline);
  };
  std::thread other([&] { refine(b); });
  refine(a);
  other.join();
  a.catch_up();
  b.catch_up();
  EXPECT_GT(a.synced_changes() + b.synced_changes(), 0);
  for (const lacam::Refiner* r : {&a, &b}) {
    EXPECT_EQ(plan_soc(s.instance, r->plan()), r->soc());
    EXPECT_LT(r->soc(), plan_soc(s.instance, s.first));
    const ValidationReport report = validate_plan(s.instance, r->plan());
    EXPECT_TRUE(report.valid()) << report.violation->message;
  }
}

}  // namespace
}  // namespace mawpf
