// The step footprint and the collision rule of SPEC 4 (model/step_footprint):
// hand cases, and a property test that cross-checks the rule, and the rule as
// read through a reservation index, against the independent validator over
// many random step pairs in both follower modes.
#include "mawpf/model/step_footprint.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "mawpf/model/instance.hpp"
#include "mawpf/model/motion_model.hpp"
#include "mawpf/validate/validator.hpp"
#include "test_util.hpp"

namespace mawpf {
namespace {

using testing::at;

// Trot = 2: heading index 0 = east, 2 = north, 4 = west, 6 = south.
constexpr int kEast = 0, kWest = 4, kSouth = 6;

ModelParams params(FollowerMode mode, int vmax = 2, int trot = 2) {
  ModelParams p;
  p.vmax = vmax;
  p.trot = trot;
  p.follower = mode;
  return p;
}

std::vector<int> swept(const StepFootprint& fp) {
  std::vector<int> out;
  fp.for_each_swept([&](int c) { out.push_back(c); });
  return out;
}
std::vector<int> entered(const StepFootprint& fp) {
  std::vector<int> out;
  fp.for_each_entered([&](int c) { out.push_back(c); });
  return out;
}

TEST(StepFootprint, CellsOfStayRotateAndMoves) {
  const auto grid = testing::inline_map(".....\n.....\n.....");
  const MotionModel model(*grid, params(FollowerMode::kForbid));
  // Rotating on the spot: start cell only, swept and entered.
  const StepFootprint rotate = model.footprint(at(*grid, 1, 1, kEast), at(*grid, 1, 1, 1));
  EXPECT_FALSE(rotate.moved());
  EXPECT_EQ(swept(rotate), std::vector<int>{grid->cell(1, 1)});
  EXPECT_EQ(entered(rotate), std::vector<int>{grid->cell(1, 1)});
  // Speed 2 west, braking to 1: advances two cells first (SPEC 3).
  const StepFootprint west = model.footprint(at(*grid, 3, 0, kWest, 2), at(*grid, 1, 0, kWest, 1));
  EXPECT_TRUE(west.moved());
  EXPECT_EQ(west.start, grid->cell(3, 0));
  EXPECT_EQ(west.end(), grid->cell(1, 0));
  EXPECT_EQ(swept(west), (std::vector<int>{grid->cell(3, 0), grid->cell(2, 0), grid->cell(1, 0)}));
  EXPECT_EQ(entered(west), (std::vector<int>{grid->cell(2, 0), grid->cell(1, 0)}));
  EXPECT_TRUE(west.sweeps(grid->cell(3, 0)));
  EXPECT_FALSE(west.enters(grid->cell(3, 0)));
  // South: one row per cell.
  const StepFootprint south = model.footprint(at(*grid, 4, 0, kSouth, 1), at(*grid, 4, 1, kSouth, 1));
  EXPECT_EQ(swept(south), (std::vector<int>{grid->cell(4, 0), grid->cell(4, 1)}));
  // The goal-hold step last -> last.
  const AgentState rest = at(*grid, 0, 2, kEast);
  EXPECT_EQ(swept(model.footprint(rest, rest)), std::vector<int>{grid->cell(0, 2)});
}

TEST(StepsCollide, FollowingSwapAndSweepThrough) {
  const auto grid = testing::inline_map(".....");
  const MotionModel model(*grid, params(FollowerMode::kForbid));
  const auto fp = [&](int x, int h, int v, int x2, int v2) {
    return model.footprint(at(*grid, x, 0, h, v), at(*grid, x2, 0, h, v2));
  };
  // B follows A into the cell A leaves.
  const StepFootprint a = fp(1, kEast, 1, 2, 1), b = fp(0, kEast, 1, 1, 1);
  EXPECT_TRUE(steps_collide(a, b, FollowerMode::kForbid));
  EXPECT_FALSE(steps_collide(a, b, FollowerMode::kAllow));
  // Swap of neighbours.
  const StepFootprint c = fp(0, kEast, 1, 1, 1), d = fp(1, kWest, 1, 0, 1);
  EXPECT_TRUE(steps_collide(c, d, FollowerMode::kForbid));
  EXPECT_TRUE(steps_collide(c, d, FollowerMode::kAllow));
  // Speed 2 through a cell whose occupant stays.
  const StepFootprint e = fp(0, kEast, 2, 2, 2), f = fp(1, kSouth, 0, 1, 0);
  EXPECT_TRUE(steps_collide(e, f, FollowerMode::kAllow));
  EXPECT_TRUE(steps_collide(f, e, FollowerMode::kAllow));
}

// A one-step index of reserved footprints, written and read only through
// CollisionRule's protocol (for_each_claim / visit_collisions), as the
// reservation tables do.
class OneStepIndex {
 public:
  OneStepIndex(const CollisionRule& rule, int cells) : rule_(&rule), claims_(cells), departs_(cells) {}
  void reserve(int agent, const StepFootprint& fp) {
    rule_->for_each_claim(
        fp, [&](int c) { claims_[c].push_back(agent); }, [&](int c) { departs_[c].push_back(agent); });
  }
  struct View {
    const OneStepIndex* x;
    int self;
    bool claimed(int c) const { return any_other(x->claims_[c]); }
    int departer(int c) const {
      const int j = single_other(x->departs_[c]);
      return j == -3 ? CollisionRule::kSeveral : j;
    }
    bool claims(int agent, int c) const {
      for (int k : x->claims_[c]) {
        if (k != self && (agent == CollisionRule::kSeveral || k == agent)) return true;
      }
      return false;
    }
    bool any_other(const std::vector<int>& v) const {
      for (int k : v) {
        if (k != self) return true;
      }
      return false;
    }
    // kNone, the one other agent, or -3 for several.
    int single_other(const std::vector<int>& v) const {
      int found = CollisionRule::kNone;
      for (int k : v) {
        if (k == self) continue;
        if (found != CollisionRule::kNone) return -3;
        found = k;
      }
      return found;
    }
  };

 private:
  const CollisionRule* rule_;
  std::vector<std::vector<int>> claims_, departs_;
};

// A random rest state on a free cell not in `taken`.
AgentState random_rest(const MotionModel& model, std::mt19937_64& rng, const std::vector<int>& taken) {
  const Grid& g = model.grid();
  for (;;) {
    const int cell = static_cast<int>(rng() % static_cast<std::uint64_t>(g.num_cells()));
    if (!g.passable(cell) || std::find(taken.begin(), taken.end(), cell) != taken.end()) continue;
    return AgentState{cell, static_cast<std::uint8_t>(rng() % model.num_headings()), 0};
  }
}

// Random legal walks of `n` agents for `steps` steps from distinct rest
// states, as a plan; successors are drawn with a bias to speeding up so that
// moving states (and sweeps over several cells) are common.
std::vector<Config> random_plan(const MotionModel& model, int n, int steps, std::mt19937_64& rng) {
  Config q;
  std::vector<int> taken;
  for (int i = 0; i < n; ++i) {
    q.push_back(random_rest(model, rng, taken));
    taken.push_back(q.back().cell);
  }
  std::vector<Config> plan = {q};
  for (int t = 0; t < steps; ++t) {
    Config next = plan.back();
    for (AgentState& s : next) {
      std::vector<AgentState> succ;
      model.for_each_successor(s, [&](const AgentState& x) {
        if (model.stop_path_is_free(x)) succ.push_back(x);
      });
      std::sort(succ.begin(), succ.end(), [](const AgentState& a, const AgentState& b) { return a.speed > b.speed; });
      // Half the time the fastest successor, else any.
      s = (rng() % 2 == 0) ? succ.front() : succ[rng() % succ.size()];
    }
    plan.push_back(next);
  }
  return plan;
}

bool is_collision_rule(const std::string& rule) {
  return rule == "vertex-collision" || rule == "swap-collision" || rule == "follower-collision";
}

struct Tally {
  int colliding = 0, free = 0, moving_pairs = 0;
};

// Runs `trials` random plans of two agents on `rows`; per plan, the first
// colliding step by the module (pairwise and through the index) must be
// the validator's.
Tally cross_check(const std::string& rows, const ModelParams& p, int trials, std::uint64_t seed) {
  const auto grid = testing::inline_map(rows);
  const MotionModel model(*grid, p);
  const CollisionRule rule(p);
  std::mt19937_64 rng(seed);
  Tally tally;
  for (int trial = 0; trial < trials; ++trial) {
    const int steps = 1 + static_cast<int>(rng() % 4);
    const std::vector<Config> plan = random_plan(model, 2, steps, rng);
    int first = -1;
    for (int t = 0; t < steps && first < 0; ++t) {
      const StepFootprint a = model.footprint(plan[t][0], plan[t + 1][0]);
      const StepFootprint b = model.footprint(plan[t][1], plan[t + 1][1]);
      if (a.moved() && b.moved()) ++tally.moving_pairs;
      const bool pair = steps_collide(a, b, p.follower);
      EXPECT_EQ(pair, steps_collide(b, a, p.follower)) << "symmetric";
      EXPECT_EQ(pair, rule.collide(a, b));
      OneStepIndex index(rule, grid->num_cells());
      index.reserve(1, b);
      EXPECT_EQ(pair, rule.collides(a, OneStepIndex::View{&index, 0})) << "index view, trial " << trial;
      if (pair) first = t;
    }
    const Instance instance = make_instance(grid, p, plan.front(), plan.back());
    const ValidationReport report = validate_plan(instance, plan);
    const bool validator_collision = !report.valid() && is_collision_rule(report.violation->rule);
    EXPECT_EQ(first >= 0, validator_collision)
        << "trial " << trial << ": " << (report.valid() ? "valid" : report.violation->message);
    if (first >= 0 && validator_collision) {
      EXPECT_EQ(report.violation->step, first) << "trial " << trial;
    }
    // Anything else the validator reports is about the random end (a goal with v > 0).
    if (!report.valid() && !validator_collision) {
      EXPECT_EQ(report.violation->rule, "wrong-goal") << report.violation->message;
    }
    (first >= 0 ? tally.colliding : tally.free) += 1;
  }
  return tally;
}

class StepFootprintProperty : public ::testing::TestWithParam<FollowerMode> {};

TEST_P(StepFootprintProperty, AgreesWithTheValidatorOnRandomStepPairs) {
  const FollowerMode mode = GetParam();
  // A small open room (many encounters) and a corridor map with walls.
  const std::string room = ".....\n.....\n.....\n.....";
  const std::string corridors = "......\n.@@.@.\n......\n..@.@@\n......";
  for (const auto& [rows, p] : {std::pair{room, params(mode, 2, 2)}, std::pair{room, params(mode, 3, 1)},
                                std::pair{corridors, params(mode, 4, 3)}}) {
    const Tally tally = cross_check(rows, p, 10000, 11 + p.vmax);
    // The sample must exercise both outcomes and steps where both agents move.
    EXPECT_GT(tally.colliding, 300) << "vmax " << p.vmax;
    EXPECT_GT(tally.free, 1000) << "vmax " << p.vmax;
    EXPECT_GT(tally.moving_pairs, 1000) << "vmax " << p.vmax;
    std::printf("vmax %d trot %d: %d plans with a collision, %d without, %d steps both moving\n", p.vmax,
                p.trot, tally.colliding, tally.free, tally.moving_pairs);
  }
}

INSTANTIATE_TEST_SUITE_P(BothModes, StepFootprintProperty,
                         ::testing::Values(FollowerMode::kForbid, FollowerMode::kAllow),
                         [](const auto& info) { return to_string(info.param); });

}  // namespace
}  // namespace mawpf
