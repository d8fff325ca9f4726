#pragma once
// `mawpf lifelong`'s flags and its pipeline, shared with the Python module
// (python/src/py_lifelong.cpp) so that one parser decides the option names,
// defaults and checks, and one function turns an instance and a task list
// into the result file (as cli_solve.hpp does for `mawpf solve`).
#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "cli/cli_common.hpp"
#include "mawpf/io/result_io.hpp"
#include "mawpf/io/tasks.hpp"
#include "mawpf/model/instance.hpp"
#include "mawpf/solvers/lifelong.hpp"

namespace mawpf::cli {

struct LifelongFlags {
  std::string map, scen, tasks, output = "result.txt";
  int agents = 0;
  std::uint64_t seed = 0;
  int verbosity = 0;
  ModelFlags model;
  FileFlags files;
  lifelong::LifelongParams params;  // its `unstick` is set from no_unstick by planner_params()
  bool no_unstick = false;          // a plain bool flag, so that --no-unstick=false means what it says
  std::string planner = "pibt";     // --planner pibt | lacam
  lifelong::LifelongParams planner_params() const {
    lifelong::LifelongParams p = params;
    p.unstick = !no_unstick;
    p.planner = planner == "lacam" ? lifelong::LifelongPlanner::kLacam : lifelong::LifelongPlanner::kPibt;
    return p;
  }
};

// Registers every flag of `mawpf lifelong` except its files and count (-m,
// -i, -N, --tasks, -o) on `app`, bound to `f` (which must outlive the parse).
void add_lifelong_setup_flags(CLI::App& app, LifelongFlags& f);
// The checks after parsing (UsageError).
void check_lifelong_flags(const LifelongFlags& f);

struct LifelongRun {
  ResultFile file;                                          // the result file's fields
  std::vector<std::pair<std::string, std::string>> extra;  // its further key=value lines
  lifelong::LifelongResult result;                          // per-step times and counters (plan moved to file)
  std::string self_check = "ok";  // the lifelong validator's verdict on the plan
};
// Runs the lifelong planner on `instance` (its goals are ignored) for `tasks`,
// replays the plan with the lifelong validator (an invalid plan is not written
// as solved) and fills the result file as `mawpf lifelong` writes it.
// Problems go to `err` as "error: ..." lines; `on_step` sees every committed step.
LifelongRun run_lifelong_on(const Instance& instance, const TaskList& tasks, const LifelongFlags& f,
                            const std::function<void(const lifelong::StepInfo&)>& on_step, std::ostream& err);

}  // namespace mawpf::cli
