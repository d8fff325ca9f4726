#include "mawpf/solvers/registry.hpp"

#include <map>
#include <stdexcept>

#include "mawpf/solvers/lacam.hpp"
#include "mawpf/solvers/lns2.hpp"
#include "mawpf/solvers/pibt.hpp"
#include "mawpf/solvers/pp.hpp"

namespace mawpf {

namespace {

// The registry: one line per solver of this build.
const std::map<std::string, SolverFn>& registry() {
  static const std::map<std::string, SolverFn> solvers = {
      {"lacam", lacam::solve},
      {"pibt", pibt::solve},
      {"lns2", lns2::solve},
      {"pp", pp::solve},
  };
  return solvers;
}

}  // namespace

std::vector<std::string> solver_names() {
  std::vector<std::string> names;
  for (const auto& [name, fn] : registry()) names.push_back(name);
  return names;
}

Result solve(const std::string& solver, const Instance& instance, const SolveOptions& options) {
  const auto it = registry().find(solver);
  if (it == registry().end()) throw std::invalid_argument("unknown solver '" + solver + "'");
  return it->second(instance, options);
}

}  // namespace mawpf
