#include "mawpf/solver.hpp"

#include <cstdio>
#include <map>
#include <stdexcept>

#include "mawpf/lacam.hpp"
#include "mawpf/pibt.hpp"
#include "mawpf/lns2.hpp"
#include "mawpf/pp.hpp"

namespace mawpf {

std::string to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::kSolved: return "solved";
    case SolveStatus::kTimeout: return "timeout";
    case SolveStatus::kUnsolvable: return "unsolvable";
    case SolveStatus::kFailed: return "failed";
  }
  return "failed";
}

void Stats::set(const std::string& key, const std::string& value) {
  for (auto& [k, v] : entries_) {
    if (k == key) {
      v = value;
      return;
    }
  }
  entries_.emplace_back(key, value);
}

void Stats::set(const std::string& key, double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", value);
  set(key, std::string(buffer));
}

const std::string* Stats::find(const std::string& key) const {
  for (const auto& [k, v] : entries_) {
    if (k == key) return &v;
  }
  return nullptr;
}

namespace {

// The registry: one line per solver of this build.
const std::map<std::string, SolverFn>& registry() {
  static const std::map<std::string, SolverFn> solvers = {
      {"lacam", lacam::solve},
      {"pibt", pibt::solve},
      {"lns2", lns2::solve},
      {"pp", pp::solve},
  };
  return solvers;
}

}  // namespace

std::vector<std::string> solver_names() {
  std::vector<std::string> names;
  for (const auto& [name, fn] : registry()) names.push_back(name);
  return names;
}

Result solve(const std::string& solver, const Instance& instance, const SolveOptions& options) {
  const auto it = registry().find(solver);
  if (it == registry().end()) throw std::invalid_argument("unknown solver '" + solver + "'");
  return it->second(instance, options);
}

std::vector<int> agent_costs(const std::vector<Config>& plan, const Config& goals) {
  std::vector<int> costs(goals.size(), 0);
  if (plan.empty()) return costs;
  for (std::size_t i = 0; i < goals.size(); ++i) {
    int t = static_cast<int>(plan.size()) - 1;
    while (t > 0 && plan[t - 1][i] == goals[i] && plan[t][i] == goals[i]) --t;
    costs[i] = (plan[t][i] == goals[i]) ? t : static_cast<int>(plan.size()) - 1;
  }
  return costs;
}

}  // namespace mawpf
