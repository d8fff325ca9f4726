#include "solvers/lifelong/task_assignment.hpp"

#include <algorithm>

namespace mawpf::lifelong {

TaskAssignment::TaskAssignment(int agents, std::vector<int> task_cells)
    : cells_(std::move(task_cells)), task_(agents, -1), per_agent_(agents, 0) {
  for (int i = 0; i < agents && next_ < cells_.size(); ++i) task_[i] = static_cast<int>(next_++);
}

const std::vector<int>& TaskAssignment::advance(const Config& q) {
  just_finished_.clear();
  for (int i = 0; i < static_cast<int>(task_.size()); ++i) {
    if (task_[i] < 0 || q[i].speed != 0 || q[i].cell != cells_[task_[i]]) continue;
    ++finished_;
    ++per_agent_[i];
    task_[i] = next_ < cells_.size() ? static_cast<int>(next_++) : -1;
    just_finished_.push_back(i);
  }
  return just_finished_;
}

std::span<const int> TaskAssignment::upcoming(int k) const {
  const std::size_t end = std::min(cells_.size(), next_ + static_cast<std::size_t>(std::max(k, 0)));
  return {cells_.data() + next_, end - next_};
}

}  // namespace mawpf::lifelong
