#pragma once
// The one solver interface: Result solve(const Instance&, const SolveOptions&).
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "mawpf/deadline.hpp"
#include "mawpf/instance.hpp"
#include "mawpf/solver_params.hpp"

namespace mawpf {

struct SolveOptions {
  Deadline deadline;
  std::uint64_t seed = 0;
  int verbosity = 0;
  SolverParams params;
};

enum class SolveStatus : std::uint8_t {
  kSolved,       // plan is a solution
  kTimeout,      // deadline reached first
  kUnsolvable,   // search space exhausted: proven no solution (complete solvers)
  kFailed,       // incomplete solver gave up before the deadline
};
std::string to_string(SolveStatus status);

// Extra key=value lines for the result file, in insertion order.
class Stats {
 public:
  void set(const std::string& key, const std::string& value);
  void set(const std::string& key, long long value) { set(key, std::to_string(value)); }
  void set(const std::string& key, double value);
  const std::vector<std::pair<std::string, std::string>>& entries() const { return entries_; }
  const std::string* find(const std::string& key) const;

 private:
  std::vector<std::pair<std::string, std::string>> entries_;
};

struct Result {
  std::vector<Config> plan;  // Q_0 .. Q_k when solved, else empty
  SolveStatus status = SolveStatus::kFailed;
  Stats stats;
};

using SolverFn = std::function<Result(const Instance&, const SolveOptions&)>;

// Names of the solvers that this build has, in a stable order.
std::vector<std::string> solver_names();
// Runs the named solver. Throws std::invalid_argument for an unknown name.
Result solve(const std::string& solver, const Instance& instance, const SolveOptions& options);

// Per-agent cost: least t with Q_t'[i] = G[i] for all t' >= t (SPEC 5).
std::vector<int> agent_costs(const std::vector<Config>& plan, const Config& goals);

}  // namespace mawpf
