#pragma once
// The plan validator (SPEC 7): checks every rule of SPEC sections 3-5 on its
// own code path; it shares only the MotionModel's geometry (swept segment) and
// map with the solvers. It is the test oracle of the project.
#include <optional>
#include <string>
#include <vector>

#include "mawpf/model/instance.hpp"
#include "mawpf/io/result_io.hpp"

namespace mawpf {

struct Violation {
  int step = -1;            // transition t -> t+1 (or configuration index t for state faults)
  std::vector<int> agents;  // agents involved
  int cell = -1;            // cell involved, -1 when none
  std::string rule;         // short rule id, e.g. "follower-collision", "rotate-while-moving"
  std::string message;      // one line: step, agents, cell and rule in words
};

struct ValidationReport {
  std::optional<Violation> violation;  // the first violation found
  long long soc = 0;                   // recomputed
  long long makespan = 0;              // recomputed
  bool valid() const { return !violation.has_value(); }
};

// Checks a plan Q_0..Q_k against the instance: Q_0 = S, Q_k = G, states in
// the model, legal steps, passable swept cells, collisions per follower mode.
ValidationReport validate_plan(const Instance& instance, const std::vector<Config>& plan);

// The same checks without the goal: Q_0 = S, every step legal and
// collision-free (lifelong plans, SPEC 8). The goals are not consulted.
ValidationReport validate_steps(const Instance& instance, const std::vector<Config>& plan);

// Checks a result file: everything above for solved results, plus the
// reported soc and makespan, agents count, and (for solved=0) no plan.
// It also requires the result's model (vmax, trot, follower), starts and
// goals to match the instance ("wrong-params", "wrong-start", "wrong-goal").
ValidationReport validate_result(const Instance& instance, const ResultFile& result);

// `mawpf validate --check-lb`: recomputes LB = sum of c*_i (SPEC 5) for the
// instance, on `threads` threads with one table alive per thread, and
// reports "wrong-soc-lb" when the result's soc_lb differs from it, or, for a
// result marked soc_lb_exact=0 (SPEC 6), when it is above it.
std::optional<Violation> check_lower_bound(const Instance& instance, const ResultFile& result, int threads);

// The single-agent rules behind validate_plan, exposed so that they can be
// tested on their own. Each returns the fault (rule id, words, cell) or
// nothing. They never consult the solvers' primitive tables: the rules are
// re-derived from SPEC sections 2 and 3.
namespace validation {

struct Fault {
  std::string rule;    // rule id as in Violation::rule
  std::string detail;  // words that explain it, without the step/agent prefix
  int cell = -1;       // cell involved, -1 when none (off-map)
};

// "(x,y)", or "off-map" for cell -1 (how parse_result encodes it).
std::string cell_text(int cell, const Grid& grid);
// "(x,y,theta,v)" that also prints out-of-model values readably.
std::string state_text(const AgentState& s, const Grid& grid, int trot);

// Cell passable, heading < 4*Trot, speed <= Vmax ("invalid-state").
std::optional<Fault> check_state_range(const MotionModel& model, const AgentState& s);
// The range checks plus "v > 0 only on a cardinal heading".
std::optional<Fault> check_state(const MotionModel& model, const AgentState& s);
// One step of SPEC 3 (movement, then speed change on the new heading).
// Expects `from` valid and `to` in range. Swept cells are not checked here.
std::optional<Fault> check_step(const MotionModel& model, const AgentState& from, const AgentState& to);
// Every swept cell of a legal step passable ("blocked-swept-cell").
std::optional<Fault> check_swept_cells(const MotionModel& model, const AgentState& from,
                                       const AgentState& to);

}  // namespace validation

}  // namespace mawpf
