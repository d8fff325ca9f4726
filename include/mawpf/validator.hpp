#pragma once
// The plan validator (SPEC 7): checks every rule of SPEC sections 3-5 on its
// own code path; it shares only the MotionModel's geometry (swept segment) and
// map with the solvers. It is the test oracle of the project.
#include <optional>
#include <string>
#include <vector>

#include "mawpf/instance.hpp"
#include "mawpf/result_io.hpp"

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

// Checks a result file: everything above for solved results, plus the
// reported soc and makespan, agents count, and (for solved=0) no plan.
ValidationReport validate_result(const Instance& instance, const ResultFile& result);

}  // namespace mawpf
