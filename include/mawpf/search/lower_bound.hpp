#pragma once
// The result file's soc_lb (SPEC 5 and 6) within a time budget: LB = sum of
// c*_i where every table fits before the deadline, else a smaller valid bound
// in which agents without an exact c*_i contribute a cheap admissible bound.
#include "mawpf/model/instance.hpp"
#include "mawpf/util/deadline.hpp"

namespace mawpf {

struct LowerBound {
  long long value = 0;
  bool exact = true;      // false: some agents contribute cheap_distance_bound only
  int exact_agents = 0;   // agents whose c*_i is in `value`
  bool unreachable = false;  // some goal state has no path (value is then meaningless)
};

// A lower bound on c*_i without search (SPEC 3): moving steps cover at most
// Vmax cells each and do not rotate; rotations (one heading unit per step,
// only at v = 0) and the first acceleration from rest happen in non-moving
// steps. So c*_i >= ceil(manhattan / Vmax) + max(rotation units, [moves]).
int cheap_distance_bound(const MotionModel& model, const AgentState& start, const AgentState& goal);

// c*_i per agent on `threads` threads, one table alive per thread, each search
// checking the deadline as it runs; agents not done by then get
// cheap_distance_bound.
LowerBound lower_bound_within(const Instance& instance, const Deadline& deadline, int threads);

}  // namespace mawpf
