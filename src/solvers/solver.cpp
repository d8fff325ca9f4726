#include "mawpf/solvers/solver.hpp"

#include <algorithm>
#include <cstdio>
#include <thread>

namespace mawpf {

int default_threads() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

std::string to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::kSolved: return "solved";
    case SolveStatus::kTimeout: return "timeout";
    case SolveStatus::kUnsolvable: return "unsolvable";
    case SolveStatus::kFailed: return "failed";
    case SolveStatus::kMemoryLimit: return "memory";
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
