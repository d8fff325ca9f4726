#pragma once
// Prioritized Planning for MAWPF (paper section "Prioritized Planning").
#include "mawpf/solvers/solver.hpp"

namespace mawpf::pp {

Result solve(const Instance& instance, const SolveOptions& options);

}  // namespace mawpf::pp
