#pragma once
// Multi-step PIBT for MAWPF (rolling horizon): the public entry point. The
// configuration generator that LaCAM shares lives in src/solvers/pibt/.
#include "mawpf/solvers/solver.hpp"

namespace mawpf::pibt {

Result solve(const Instance& instance, const SolveOptions& options);

}  // namespace mawpf::pibt
