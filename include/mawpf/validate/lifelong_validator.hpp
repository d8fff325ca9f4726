#pragma once
// The lifelong oracle (SPEC 8): every step of the plan checked as in
// validate_steps, and every finish recomputed from the plan and the task
// file with the assignment rule, re-derived here on its own code path.
#include <vector>

#include "mawpf/io/result_io.hpp"
#include "mawpf/validate/validator.hpp"

namespace mawpf {

struct LifelongReport {
  ValidationReport steps;           // the step checks (violation, if any, is also in `violation`)
  std::optional<Violation> violation;
  long long tasks_finished = 0;     // recomputed
  int steps_count = 0;              // T = configurations - 1
  std::vector<int> finished_per_agent;
  std::vector<int> finish_times;    // t of every finish, in order (index order within a t)
  std::vector<int> finish_agents;   // the agent of every finish, same order
  std::vector<int> next_tasks;      // the task it got then (index in the file), -1: none left
  bool valid() const { return !violation.has_value(); }
};

// Recomputes the finishes of `plan` (Q_0..Q_T) for task cells in file order.
// Also checks the steps (validate_steps).
LifelongReport validate_lifelong_plan(const Instance& instance, const std::vector<Config>& plan,
                                      const std::vector<int>& task_cells);

// A lifelong result file: header (agents, model, starts), lifelong=1, steps,
// the plan, and the reported tasks_finished, throughput (= K/T) and, when
// present, agents_never_finished against the recomputed ones.
LifelongReport validate_lifelong_result(const Instance& instance, const ResultFile& result,
                                        const std::vector<int>& task_cells);

}  // namespace mawpf
