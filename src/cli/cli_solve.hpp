#pragma once
// `mawpf solve`'s flags and its pipeline, shared with the Python module
// (python/src/) so that one parser decides the option names, their defaults
// and their checks, and one function turns an instance into the result file.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <iosfwd>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "cli/cli_common.hpp"
#include "mawpf/io/result_io.hpp"
#include "mawpf/model/instance.hpp"
#include "mawpf/solvers/solver.hpp"

namespace mawpf::cli {

struct SolveFlags {
  std::string map, scen, output = "result.txt", solver = "lacam";
  std::string pibt_variant = to_string(PibtParams{}.variant);
  std::string neighborhood = to_string(Lns2Params{}.neighborhood);
  std::string anytime_mode = to_string(LacamParams{}.anytime_mode);
  std::string lanes = to_string(TableParams{}.lanes);
  int agents = 0;
  double seconds = 10.0;
  std::size_t mem_limit_mb = 0;  // 0: no budget
  std::uint64_t seed = 0;
  int verbosity = 0;
  int threads = default_threads();
  ModelFlags model;
  FileFlags files;
  SolverParams params;
  bool no_prune = false, no_division_sort = false;
  // Flags that belong to some solvers only: giving one to another solver is an error.
  std::vector<std::pair<CLI::Option*, std::set<std::string>>> solver_flags;
};

// Registers every flag of `mawpf solve` except its files and count (-m, -i,
// -N, -o) on `app`, bound to `f` (which must outlive the parse and the check).
void add_solve_setup_flags(CLI::App& app, SolveFlags& f);
// Its part for the solvers' parameters (cli_solver_flags.cpp).
void add_solver_flags(CLI::App& app, SolveFlags& f);
// The checks after parsing: solver name, solver-specific flags, -N, -t (UsageError).
void check_solve_flags(const SolveFlags& f);
// The instance of -m, -i, -N, --seed and the model flags, as `mawpf solve` reads it.
Instance load_solve_instance(const SolveFlags& f);

struct SolveRun {
  ResultFile file;                                          // the result file's fields
  std::vector<std::pair<std::string, std::string>> extra;  // its further key=value lines
  SolveStatus status = SolveStatus::kFailed;
  std::string self_check = "ok";  // the validator's verdict on a plan reported solved
};
// Runs f's solver on `instance` (deadline from -t, started here), checks a
// solved plan with the validator (an invalid one becomes kFailed) and fills
// the result file as `mawpf solve` writes it. The solver's log lines go to `log`.
SolveRun run_solve_on(const Instance& instance, const SolveFlags& f, std::ostream& log);

}  // namespace mawpf::cli
