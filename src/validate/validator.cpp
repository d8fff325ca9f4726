// The plan validator: scans a plan step by step in time order and reports
// the first violation of SPEC sections 3-5. Within one step the order is
// fixed (state faults, step legality, swept cells, collisions) so that the
// report is deterministic and names the most basic fault first.
#include "mawpf/validate/validator.hpp"

#include <algorithm>

#include "mawpf/solvers/solver.hpp"

namespace mawpf {

namespace {

using validation::cell_text;
using validation::Fault;
using validation::state_text;

// Cell -> agent map for one step. Resetting only the touched cells keeps a
// step O(n * Vmax) even on large maps, instead of O(cells) or O(n^2) pairs.
class CellMap {
 public:
  explicit CellMap(int cells) : owner_(static_cast<std::size_t>(cells), -1) {}
  int get(int cell) const { return owner_[cell]; }
  void set(int cell, int agent) {
    if (owner_[cell] < 0) touched_.push_back(cell);
    owner_[cell] = agent;
  }
  void clear() {
    for (int c : touched_) owner_[c] = -1;
    touched_.clear();
  }

 private:
  std::vector<int> owner_;
  std::vector<int> touched_;
};

// "accelerate-non-cardinal" -> "accelerate non-cardinal": the id in words.
std::string rule_words(std::string rule) {
  std::replace(rule.begin(), rule.end(), '-', ' ');
  for (std::size_t pos = rule.find("non "); pos != std::string::npos; pos = rule.find("non ", pos)) {
    rule[pos + 3] = '-';
  }
  return rule;
}

std::string config_prefix(int t) { return "configuration " + std::to_string(t); }
std::string step_prefix(int t) { return "step " + std::to_string(t) + "->" + std::to_string(t + 1); }

// The one-line message: "<where>: agents a and b: cell (x,y): <rule> (<detail>)".
Violation make_violation(int step, std::vector<int> agents, int cell, const std::string& rule,
                         const std::string& where, const std::string& detail, const Grid& grid) {
  std::string message = where;
  if (agents.size() == 1) message += ": agent " + std::to_string(agents[0]);
  if (agents.size() == 2) message += ": agents " + std::to_string(agents[0]) + " and " + std::to_string(agents[1]);
  if (cell >= 0) message += ": cell " + cell_text(cell, grid);
  message += ": " + rule_words(rule) + " (" + detail + ")";
  return Violation{step, std::move(agents), cell, rule, std::move(message)};
}

bool contains(const std::vector<int>& cells, int cell) {
  return std::find(cells.begin(), cells.end(), cell) != cells.end();
}

// Index of the first agent whose states differ, -1 when equal.
int first_difference(const Config& a, const Config& b) {
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (a[i] != b[i]) return static_cast<int>(i);
  }
  return a.size() == b.size() ? -1 : static_cast<int>(n);
}

class PlanChecker {
 public:
  PlanChecker(const Instance& instance, const std::vector<Config>& plan, bool require_goal = true)
      : instance_(instance),
        require_goal_(require_goal),
        model_(*instance.model),
        grid_(*instance.grid),
        plan_(plan),
        allow_(instance.params().follower == FollowerMode::kAllow),
        claimed_(instance.grid->num_cells()),
        starts_(instance.grid->num_cells()) {}

  std::optional<Violation> run() {
    if (plan_.empty()) return make_violation(-1, {}, -1, "empty-plan", "plan", "no configurations", grid_);
    if (require_goal_ && instance_.goals.size() != instance_.starts.size()) {
      return make_violation(-1, {}, -1, "agent-count", "instance",
                            std::to_string(instance_.starts.size()) + " starts but " +
                                std::to_string(instance_.goals.size()) + " goals",
                            grid_);
    }
    if (auto v = check_states(0)) return v;
    if (auto v = check_start()) return v;
    for (int t = 0; t + 1 < static_cast<int>(plan_.size()); ++t) {
      if (auto v = check_states(t + 1)) return v;
      if (auto v = check_steps(t)) return v;
      if (auto v = check_collisions(t)) return v;
    }
    return require_goal_ ? check_goal() : std::nullopt;
  }

 private:
  int n() const { return instance_.num_agents(); }

  Violation agent_fault(int step, int agent, const std::string& where, const Fault& f) const {
    return make_violation(step, {agent}, f.cell, f.rule, where, f.detail, grid_);
  }

  // Agent count and states of Q_t. Q_0 gets the full state check; later
  // configurations only the range checks, because "v > 0 on a non-cardinal
  // heading" there is the result of a step and is named by its step rule.
  std::optional<Violation> check_states(int t) const {
    const Config& q = plan_[t];
    if (static_cast<int>(q.size()) != n()) {
      return make_violation(t, {}, -1, "agent-count", config_prefix(t),
                            std::to_string(q.size()) + " states for " + std::to_string(n()) + " agents", grid_);
    }
    for (int i = 0; i < n(); ++i) {
      auto f = t == 0 ? validation::check_state(model_, q[i]) : validation::check_state_range(model_, q[i]);
      if (f) return agent_fault(t, i, config_prefix(t), *f);
    }
    return std::nullopt;
  }

  std::optional<Violation> check_start() {
    const Config& q = plan_[0];
    const int trot = model_.trot();
    for (int i = 0; i < n(); ++i) {
      const AgentState& s = instance_.starts[i];
      if (q[i] != s) {
        return agent_fault(0, i, config_prefix(0),
                           Fault{"wrong-start", "state " + state_text(q[i], grid_, trot) + " but the start is " +
                                                    state_text(s, grid_, trot),
                                 q[i].cell});
      }
      if (s.speed != 0) {
        return agent_fault(0, i, config_prefix(0), Fault{"wrong-start", "start states must be at rest", s.cell});
      }
    }
    claimed_.clear();
    for (int i = 0; i < n(); ++i) {
      const int other = claimed_.get(q[i].cell);
      if (other >= 0) {
        return make_violation(0, {other, i}, q[i].cell, "start-cells-not-distinct", config_prefix(0),
                              "both agents start in this cell", grid_);
      }
      claimed_.set(q[i].cell, i);
    }
    return std::nullopt;
  }

  // Per-agent legality of t -> t+1, then passability of the swept cells.
  std::optional<Violation> check_steps(int t) const {
    const Config &from = plan_[t], &to = plan_[t + 1];
    for (int i = 0; i < n(); ++i) {
      if (auto f = validation::check_step(model_, from[i], to[i])) return agent_fault(t, i, step_prefix(t), *f);
    }
    for (int i = 0; i < n(); ++i) {
      if (from[i].cell == to[i].cell) continue;
      if (auto f = validation::check_swept_cells(model_, from[i], to[i])) {
        return agent_fault(t, i, step_prefix(t), *f);
      }
    }
    // Safety net: a legal step from a valid state always lands in a valid state.
    for (int i = 0; i < n(); ++i) {
      if (auto f = validation::check_state(model_, to[i])) return agent_fault(t + 1, i, config_prefix(t + 1), *f);
    }
    return std::nullopt;
  }

  // Cells an agent claims in a step: all swept cells under forbid; under
  // allow the entered ones (Swept \ {p} when it changed cell, else {p}).
  void claimed_cells(const AgentState& from, const AgentState& to, std::vector<int>& out) const {
    out.clear();
    model_.for_each_swept_cell(from.cell, to.cell, [&](int c) { out.push_back(c); });
    if (allow_ && from.cell != to.cell) out.erase(out.begin());
  }

  std::optional<Violation> check_collisions(int t) {
    const Config &from = plan_[t], &to = plan_[t + 1];
    claimed_.clear();
    for (int i = 0; i < n(); ++i) {
      claimed_cells(from[i], to[i], buffer_);
      for (int c : buffer_) {
        const int j = claimed_.get(c);
        if (j >= 0 && j != i) return collision(t, j, i, c);
        claimed_.set(c, i);
      }
    }
    return allow_ ? find_swap(t) : std::nullopt;
  }

  // Under allow a swap is not an Entered overlap: p_j in Entered_i and p_i in Entered_j.
  std::optional<Violation> find_swap(int t) {
    const Config &from = plan_[t], &to = plan_[t + 1];
    starts_.clear();
    for (int j = 0; j < n(); ++j) starts_.set(from[j].cell, j);
    for (int i = 0; i < n(); ++i) {
      if (from[i].cell == to[i].cell) continue;
      claimed_cells(from[i], to[i], buffer_);
      for (int c : buffer_) {
        const int j = starts_.get(c);
        if (j < 0 || j == i || from[j].cell == to[j].cell) continue;
        claimed_cells(from[j], to[j], other_);
        if (contains(other_, from[i].cell)) return collision(t, std::min(i, j), std::max(i, j), c);
      }
    }
    return std::nullopt;
  }

  // Names the collision of agents a < b found in `cell` (SPEC 4 words).
  Violation collision(int t, int a, int b, int cell) const {
    const AgentState &fa = plan_[t][a], &fb = plan_[t][b], &ta = plan_[t + 1][a], &tb = plan_[t + 1][b];
    const std::vector<int> sa = model_.swept_cells(fa.cell, ta.cell), sb = model_.swept_cells(fb.cell, tb.cell);
    const bool a_start_in_b = contains(sb, fa.cell), b_start_in_a = contains(sa, fb.cell);
    const std::string where = step_prefix(t);
    if (ta.cell == tb.cell) {
      return make_violation(t, {a, b}, ta.cell, "vertex-collision", where, "both agents end the step in this cell",
                            grid_);
    }
    if (a_start_in_b && b_start_in_a) {
      return make_violation(t, {a, b}, cell, "swap-collision", where,
                            "agents exchange cells " + cell_text(fa.cell, grid_) + " and " +
                                cell_text(fb.cell, grid_),
                            grid_);
    }
    const std::string as = std::to_string(a), bs = std::to_string(b);
    // Under allow, entering a cell the occupant leaves is fine, so only a
    // staying occupant makes "enters a cell it occupies" the fault.
    const bool a_hit = a_start_in_b && (!allow_ || fa.cell == ta.cell);
    const bool b_hit = b_start_in_a && (!allow_ || fb.cell == tb.cell);
    const std::string stays = allow_ ? " and does not leave" : "";
    if (a_hit) {
      return make_violation(t, {a, b}, fa.cell, "follower-collision", where,
                            "agent " + bs + " enters a cell agent " + as + " occupies" + stays, grid_);
    }
    if (b_hit) {
      return make_violation(t, {a, b}, fb.cell, "follower-collision", where,
                            "agent " + as + " enters a cell agent " + bs + " occupies" + stays, grid_);
    }
    const std::string words = allow_ ? "both agents enter this cell during the step"
                                     : "the swept cells of both agents meet in this cell";
    return make_violation(t, {a, b}, cell, "follower-collision", where, words, grid_);
  }

  std::optional<Violation> check_goal() const {
    const int k = static_cast<int>(plan_.size()) - 1;
    const Config& q = plan_[k];
    const int trot = model_.trot();
    for (int i = 0; i < n(); ++i) {
      const AgentState& g = instance_.goals[i];
      if (q[i] != g) {
        return agent_fault(k, i, config_prefix(k),
                           Fault{"wrong-goal", "ends in " + state_text(q[i], grid_, trot) + " but the goal is " +
                                                   state_text(g, grid_, trot),
                                 q[i].cell});
      }
      // Agents stay at their goals forever after Q_k, which needs v = 0.
      if (g.speed != 0) {
        return agent_fault(k, i, config_prefix(k), Fault{"wrong-goal", "goal states must be at rest", g.cell});
      }
    }
    return std::nullopt;
  }

  const Instance& instance_;
  bool require_goal_;  // false for lifelong plans (SPEC 8): no final configuration
  const MotionModel& model_;
  const Grid& grid_;
  const std::vector<Config>& plan_;
  bool allow_;
  CellMap claimed_;  // cell -> agent that claimed it in the current step
  CellMap starts_;   // cell -> agent at that cell at time t (swap search)
  std::vector<int> buffer_, other_;
};

bool all_sizes_match(const std::vector<Config>& plan, std::size_t n) {
  return std::all_of(plan.begin(), plan.end(), [n](const Config& q) { return q.size() == n; });
}

Violation result_violation(const std::string& rule, const std::string& detail, const Grid& grid) {
  return make_violation(-1, {}, -1, rule, "result", detail, grid);
}

bool same_params(const ModelParams& a, const ModelParams& b) {
  return a.vmax == b.vmax && a.trot == b.trot && a.follower == b.follower;
}

// Header checks of a result against the instance it claims to solve.
std::optional<Violation> check_result_header(const Instance& instance, const ResultFile& result) {
  const Grid& grid = *instance.grid;
  if (result.agents != instance.num_agents()) {
    return result_violation("wrong-agents",
                            "agents=" + std::to_string(result.agents) + " but the instance has " +
                                std::to_string(instance.num_agents()) + " agents",
                            grid);
  }
  const ModelParams& p = instance.params();
  if (!same_params(result.params, p)) {
    return result_violation("wrong-params",
                            "vmax/trot/follower differ from the instance's (vmax=" + std::to_string(p.vmax) +
                                " trot=" + std::to_string(p.trot) + " follower=" + to_string(p.follower) + ")",
                            grid);
  }
  if (const int i = first_difference(result.starts, instance.starts); i >= 0) {
    return result_violation("wrong-start", "starts= differs from the instance at agent " + std::to_string(i), grid);
  }
  if (const int i = first_difference(result.goals, instance.goals); i >= 0) {
    return result_violation("wrong-goal", "goals= differs from the instance at agent " + std::to_string(i), grid);
  }
  if (!result.solved && !result.plan.empty()) {
    return result_violation("unsolved-with-plan",
                            "solved=0 but " + std::to_string(result.plan.size()) + " solution lines", grid);
  }
  return std::nullopt;
}

}  // namespace

ValidationReport validate_plan(const Instance& instance, const std::vector<Config>& plan) {
  ValidationReport report;
  report.violation = PlanChecker(instance, plan).run();
  const auto n = static_cast<std::size_t>(instance.num_agents());
  if (!plan.empty()) report.makespan = static_cast<long long>(plan.size()) - 1;
  // Costs are only defined when every configuration has n states.
  if (!plan.empty() && instance.goals.size() == n && all_sizes_match(plan, n)) {
    for (int c : agent_costs(plan, instance.goals)) report.soc += c;
  }
  return report;
}

ValidationReport validate_steps(const Instance& instance, const std::vector<Config>& plan) {
  ValidationReport report;
  report.violation = PlanChecker(instance, plan, false).run();
  if (!plan.empty()) report.makespan = static_cast<long long>(plan.size()) - 1;
  return report;
}

ValidationReport validate_result(const Instance& instance, const ResultFile& result) {
  ValidationReport report;
  if (auto v = check_result_header(instance, result)) {
    report.violation = std::move(v);
    return report;
  }
  if (!result.solved) return report;  // nothing more to check: no plan
  report = validate_plan(instance, result.plan);
  if (!report.valid()) return report;
  const Grid& grid = *instance.grid;
  if (result.soc != report.soc) {
    report.violation = result_violation(
        "wrong-soc", "soc=" + std::to_string(result.soc) + " but the plan's is " + std::to_string(report.soc), grid);
  } else if (result.makespan != report.makespan) {
    report.violation = result_violation("wrong-makespan",
                                        "makespan=" + std::to_string(result.makespan) + " but the plan's is " +
                                            std::to_string(report.makespan),
                                        grid);
  } else if (result.soc_lb > result.soc) {
    // A lower bound above the plan's own cost is a false claim.
    report.violation = result_violation("soc-lb-above-soc",
                                        "soc_lb=" + std::to_string(result.soc_lb) + " is above soc=" +
                                            std::to_string(result.soc),
                                        grid);
  }
  return report;
}

}  // namespace mawpf
