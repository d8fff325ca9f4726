#pragma once
// The solver registry: names -> solve functions. Kept apart from the solver
// interface (solver.hpp) so that solvers depend only downwards.
#include <functional>
#include <string>
#include <vector>

#include "mawpf/solvers/solver.hpp"

namespace mawpf {

using SolverFn = std::function<Result(const Instance&, const SolveOptions&)>;

// Names of the solvers that this build has, in a stable order.
std::vector<std::string> solver_names();
// Runs the named solver. Throws std::invalid_argument for an unknown name.
Result solve(const std::string& solver, const Instance& instance, const SolveOptions& options);

}  // namespace mawpf
