#pragma once
// The planner's bookkeeping of the SPEC 8 assignment rule: at t = 0 agent i
// gets task i; an agent finishes when it stands on its task's cell at rest
// at a t after the one it got the task at, and then gets the next unassigned
// task (agents finishing at the same t in index order). The validator
// re-derives the same rule on its own code path.
#include <span>
#include <vector>

#include "mawpf/model/state.hpp"

namespace mawpf::lifelong {

class TaskAssignment {
 public:
  TaskAssignment(int agents, std::vector<int> task_cells);
  // Task index of agent i, -1 when idle (the file ran out).
  int task(int i) const { return task_[i]; }
  int cell(int i) const { return task_[i] < 0 ? -1 : cells_[task_[i]]; }
  // Applies the rule to Q_t (t >= 1, called once per t in order); returns the
  // agents that finished at t, in index order (each already has its next task).
  const std::vector<int>& advance(const Config& q);
  long long finished() const { return finished_; }
  const std::vector<int>& finished_per_agent() const { return per_agent_; }
  // Cells of the next `k` unassigned tasks (fewer near the end of the file).
  std::span<const int> upcoming(int k) const;

 private:
  std::vector<int> cells_;
  std::vector<int> task_;
  std::vector<int> per_agent_;
  std::vector<int> just_finished_;
  std::size_t next_ = 0;
  long long finished_ = 0;
};

}  // namespace mawpf::lifelong
