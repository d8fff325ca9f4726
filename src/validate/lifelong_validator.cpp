// The lifelong oracle: the step checks of validate_steps, then the SPEC 8
// assignment rule replayed over the plan, then the result's counts.
#include "mawpf/validate/lifelong_validator.hpp"

#include <cmath>

#include "mawpf/io/text.hpp"

namespace mawpf {

namespace {

Violation lifelong_violation(const std::string& rule, const std::string& detail) {
  Violation v;
  v.rule = rule;
  v.message = "result: " + rule + " (" + detail + ")";
  return v;
}

// SPEC 8, literally: task k goes to agent k at t = 0; at each t >= 1 the
// agents (index order) that stand on their task's cell with v = 0 finish
// it and take the next task of the file, if any.
void replay_finishes(const std::vector<Config>& plan, const std::vector<int>& cells, LifelongReport& report) {
  const std::size_t n = plan.empty() ? 0 : plan[0].size();
  std::vector<long long> task(n, -1);
  std::size_t next = 0;
  for (std::size_t i = 0; i < n && next < cells.size(); ++i) task[i] = static_cast<long long>(next++);
  report.finished_per_agent.assign(n, 0);
  for (std::size_t t = 1; t < plan.size(); ++t) {
    for (std::size_t i = 0; i < n; ++i) {
      const AgentState& s = plan[t][i];
      if (task[i] < 0 || s.speed != 0 || s.cell != cells[task[i]]) continue;
      ++report.tasks_finished;
      ++report.finished_per_agent[i];
      report.finish_times.push_back(static_cast<int>(t));
      report.finish_agents.push_back(static_cast<int>(i));
      task[i] = next < cells.size() ? static_cast<long long>(next++) : -1;
      report.next_tasks.push_back(static_cast<int>(task[i]));
    }
  }
}

std::optional<Violation> check_integer_key(const ResultFile& r, const std::string& key, long long expected,
                                           bool required) {
  const auto it = r.keys.find(key);
  if (it == r.keys.end()) {
    if (!required) return std::nullopt;
    return lifelong_violation("missing-" + key, "the result has no '" + key + "' key");
  }
  const auto v = parse_double(it->second);
  if (!v || *v != static_cast<double>(expected)) {
    return lifelong_violation("wrong-" + key, key + "=" + it->second + " but the plan's is " + std::to_string(expected));
  }
  return std::nullopt;
}

std::optional<Violation> check_counts(const ResultFile& r, const LifelongReport& report) {
  if (auto v = check_integer_key(r, "steps", report.steps_count, true)) return v;
  if (auto v = check_integer_key(r, "tasks_finished", report.tasks_finished, true)) return v;
  long long never = 0;
  for (int k : report.finished_per_agent) never += k == 0 ? 1 : 0;
  if (auto v = check_integer_key(r, "agents_never_finished", never, false)) return v;
  const auto it = r.keys.find("throughput");
  if (it == r.keys.end()) return lifelong_violation("missing-throughput", "the result has no 'throughput' key");
  const double expected = report.steps_count > 0 ? static_cast<double>(report.tasks_finished) / report.steps_count : 0;
  const auto v = parse_double(it->second);
  // The file prints K/T with 6 significant digits or more.
  if (!v || std::abs(*v - expected) > 1e-5 * std::max(1.0, expected)) {
    return lifelong_violation("wrong-throughput", "throughput=" + it->second + " but K/T is " +
                                                      std::to_string(report.tasks_finished) + "/" +
                                                      std::to_string(report.steps_count));
  }
  return std::nullopt;
}

}  // namespace

LifelongReport validate_lifelong_plan(const Instance& instance, const std::vector<Config>& plan,
                                      const std::vector<int>& task_cells) {
  LifelongReport report;
  report.steps = validate_steps(instance, plan);
  report.violation = report.steps.violation;
  report.steps_count = plan.empty() ? 0 : static_cast<int>(plan.size()) - 1;
  if (report.valid()) replay_finishes(plan, task_cells, report);
  return report;
}

LifelongReport validate_lifelong_result(const Instance& instance, const ResultFile& result,
                                        const std::vector<int>& task_cells) {
  LifelongReport report;
  if (!result.lifelong) {
    report.violation = lifelong_violation("not-lifelong", "--tasks given but the result has no lifelong=1");
    return report;
  }
  if (result.agents != instance.num_agents()) {
    report.violation = lifelong_violation("wrong-agents", "agents=" + std::to_string(result.agents) +
                                                              " but the scenario gives " +
                                                              std::to_string(instance.num_agents()));
    return report;
  }
  const ModelParams &a = result.params, &b = instance.params();
  if (a.vmax != b.vmax || a.trot != b.trot || a.follower != b.follower) {
    report.violation = lifelong_violation("wrong-params", "vmax/trot/follower differ from the instance's");
    return report;
  }
  if (result.starts != instance.starts) {
    report.violation = lifelong_violation("wrong-start", "starts= differs from the scenario's");
    return report;
  }
  if (!result.solved) {
    if (!result.plan.empty()) report.violation = lifelong_violation("unsolved-with-plan", "solved=0 with a plan");
    return report;
  }
  report = validate_lifelong_plan(instance, result.plan, task_cells);
  if (report.valid()) report.violation = check_counts(result, report);
  return report;
}

}  // namespace mawpf
