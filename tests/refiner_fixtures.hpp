#pragma once
// What the refiner tests share: a crowded instance with LaCAM's first plan,
// and the SoC of a plan.
#include <gtest/gtest.h>

#include <numeric>
#include <vector>

#include "mawpf/io/scenario.hpp"
#include "mawpf/solvers/lacam.hpp"
#include "test_util.hpp"

namespace mawpf::testing {

struct Solved {
  Instance instance;
  std::vector<Config> first;  // LaCAM's first plan
};

// 120 agents on empty-32-32: a first plan with plenty left to refine.
inline Solved crowded() {
  Solved s{generate_instance(shared_map("empty-32-32"), 120, ModelParams{}, 7), {}};
  const Result r = lacam::solve(s.instance, solve_options(7, 60000));
  EXPECT_EQ(r.status, SolveStatus::kSolved);
  s.first = r.plan;
  return s;
}

inline long long plan_soc(const Instance& instance, const std::vector<Config>& plan) {
  const std::vector<int> costs = agent_costs(plan, instance.goals);
  return std::accumulate(costs.begin(), costs.end(), 0LL);
}

}  // namespace mawpf::testing
