#pragma once
// The one solver interface: Result solve(const Instance&, const SolveOptions&).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mawpf/util/deadline.hpp"
#include "mawpf/model/instance.hpp"
#include "mawpf/solvers/solver_params.hpp"

namespace mawpf {

// All cores of the machine (std::thread::hardware_concurrency()), at least 1.
int default_threads();

// Receives one progress line (no trailing newline) from a solver.
using LogFn = std::function<void(std::string_view line)>;

struct SolveOptions {
  Deadline deadline;
  std::uint64_t seed = 0;
  int verbosity = 0;
  SolverParams params;
  // Threads for the distance-table warm-up; with lacam --anytime, 2 or more
  // also give it a second thread (LacamParams::portfolio, parallel_refine).
  // Values below 1 count as 1.
  int threads = default_threads();
  // Where progress lines go (the CLI sets its error stream); empty: nowhere.
  LogFn log;

  // True when a line of this verbosity level is wanted and has somewhere to go.
  bool logs(int level) const { return verbosity >= level && static_cast<bool>(log); }
};

enum class SolveStatus : std::uint8_t {
  kSolved,       // plan is a solution
  kTimeout,      // deadline reached first
  kUnsolvable,   // search space exhausted: proven no solution (complete solvers)
  kFailed,       // incomplete solver gave up before the deadline
  kMemoryLimit,  // stopped at the memory budget (solve --mem-limit); written "memory"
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
  // LB of SPEC 5 (sum of c*_i) when the solver got that far; soc_lb_exact is
  // false when a smaller valid lower bound stands in for it (SPEC 6).
  std::optional<long long> soc_lb;
  bool soc_lb_exact = true;
  int soc_lb_exact_agents = 0;  // agents with their exact c*_i in soc_lb, when !soc_lb_exact
  Stats stats;
};

// Per-agent cost: least t with Q_t'[i] = G[i] for all t' >= t (SPEC 5).
std::vector<int> agent_costs(const std::vector<Config>& plan, const Config& goals);

}  // namespace mawpf
