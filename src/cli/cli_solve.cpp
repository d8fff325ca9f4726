// `mawpf solve`: read map and scenario, run a solver, write the result file.
#include <bit>
#include <iostream>
#include <numeric>
#include <memory>
#include <set>
#include <string_view>
#include <vector>

#include "cli/cli_common.hpp"
#include "cli/cli_internal.hpp"
#include "cli/cli_numbers.hpp"
#include "cli/cli_solve.hpp"
#include "mawpf/io/text.hpp"
#include "mawpf/search/lower_bound.hpp"
#include "mawpf/io/result_io.hpp"
#include "mawpf/io/scenario.hpp"
#include "mawpf/solvers/registry.hpp"
#include "mawpf/validate/validator.hpp"

namespace mawpf::cli {

void check_solve_flags(const SolveFlags& f) {
  const auto names = solver_names();
  if (std::find(names.begin(), names.end(), f.solver) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw UsageError("--solver: unknown solver " + quote(f.solver) + " (this build has: " + list + ")");
  }
  for (const auto& [opt, solvers] : f.solver_flags) {
    if (opt->count() > 0 && !solvers.count(f.solver)) {
      throw UsageError(opt->get_name() + " does not apply to --solver " + f.solver);
    }
  }
  if (f.agents < 1) throw UsageError("-N must be at least 1");
  for (const auto& [opt, solvers] : f.solver_flags) {
    const std::string name = opt->get_name();
    if (opt->count() > 0 && name.rfind("--anytime-", 0) == 0 && !f.params.lacam.anytime)
      throw UsageError(name + " needs --anytime");
    if (opt->count() > 0 && name.rfind("--refine-", 0) == 0 && !f.params.lacam.anytime)
      throw UsageError(name + " needs --anytime");
  }
  if (!(f.seconds > 0)) throw UsageError("-t must be positive");
}

namespace {

ResultFile make_result_file(const Instance& instance, const SolveFlags& f, const Result& result,
                            double comp_time_ms, long long lower_bound) {
  ResultFile file;
  file.agents = instance.num_agents();
  file.map_file = instance.map_file;
  file.solver = f.solver;
  file.solved = result.status == SolveStatus::kSolved;
  file.soc_lb = lower_bound;
  if (file.solved) {
    const auto costs = agent_costs(result.plan, instance.goals);
    for (int c : costs) file.soc += c;
    file.makespan = static_cast<long long>(result.plan.size()) - 1;
    file.plan = result.plan;
  }
  file.comp_time_ms = comp_time_ms;
  file.params = instance.params();
  file.starts = instance.starts;
  file.goals = instance.goals;
  return file;
}

// LB: the solver's own figure when it reports one (every solver reports it
// once its tables are warm), else computed here within what is left of the
// time limit, on --threads threads with at most that many tables alive
// (SPEC 6: a smaller valid bound, soc_lb_exact=0, where the exact one does not fit).
LowerBound compute_lower_bound(const Instance& instance, const Result& result, const Deadline& deadline,
                               int threads) {
  if (result.soc_lb) {
    const int exact_agents = result.soc_lb_exact ? instance.num_agents() : result.soc_lb_exact_agents;
    return LowerBound{*result.soc_lb, result.soc_lb_exact, exact_agents, false};
  }
  return lower_bound_within(instance, deadline, threads);
}

}  // namespace

Instance load_solve_instance(const SolveFlags& f) {
  const ModelParams params = f.model.to_params();
  refuse_output_over_input(f.output, {f.map, f.scen});  // before any work
  auto grid = load_shared_map(f.map, f.files);
  const Scenario scenario = load_scenario_file(f.scen, f.files);
  Instance instance = build_instance(grid, scenario, f.agents, params, f.seed);
  instance.map_file = f.map;
  return instance;
}

SolveRun run_solve_on(const Instance& instance, const SolveFlags& f, std::ostream& log) {
  auto memory = f.mem_limit_mb > 0 ? std::make_shared<MemoryWatch>(f.mem_limit_mb << 20) : nullptr;
  SolveOptions options;
  // Anytime solvers stop early by the time their best plan takes to write (SPEC 7).
  options.deadline = Deadline(f.seconds * 1000.0, memory).with_output_reserve();
  options.seed = f.seed;
  options.verbosity = f.verbosity;
  options.params = f.params;
  options.params.pibt.prune = !f.no_prune;
  options.params.pibt.division_sort = !f.no_division_sort;
  // Both names were checked by CLI11 (IsMember) at parse time.
  options.params.pibt.variant = parse_pibt_variant(f.pibt_variant).value();
  options.params.lns2.neighborhood = parse_lns2_neighborhood(f.neighborhood).value();
  options.params.lacam.anytime_mode = parse_anytime_mode(f.anytime_mode).value();
  options.params.tables.lanes = parse_lane_mode(f.lanes).value();
  options.threads = f.threads;
  options.log = [&log](std::string_view line) { log << line << "\n"; };
  Result result = solve(f.solver, instance, options);
  // A run stopped by the budget reports it (solvers see an expired deadline).
  if (result.status != SolveStatus::kSolved && options.deadline.memory_exceeded()) {
    result.status = SolveStatus::kMemoryLimit;
  }
  const double comp_time_ms = options.deadline.elapsed_ms();

  // Safety net: a plan that the validator rejects is never written as solved.
  SolveRun run;
  if (result.status == SolveStatus::kSolved) {
    const auto report = validate_plan(instance, result.plan);
    if (!report.valid()) {
      run.self_check = report.violation->message;
      result.status = SolveStatus::kFailed;
      result.plan.clear();
    }
  }
  const LowerBound lower_bound = compute_lower_bound(instance, result, options.deadline, options.threads);
  run.file = make_result_file(instance, f, result, comp_time_ms, lower_bound.value);
  run.status = result.status;
  run.extra = {{"status", to_string(result.status)}, {"seed", std::to_string(f.seed)}};
  if (!f.scen.empty()) run.extra.push_back({"scen_file", f.scen});
  if (!lower_bound.exact) {
    run.extra.push_back({"soc_lb_exact", "0"});
    run.extra.push_back({"soc_lb_exact_agents", std::to_string(lower_bound.exact_agents)});
  }
  if (run.self_check != "ok") run.extra.push_back({"self_check", run.self_check});
  for (const auto& kv : result.stats.entries()) run.extra.push_back(kv);
  return run;
}

namespace {

int run_solve(const SolveFlags& f, Streams io) {
  const Deadline reading;  // SPEC 7: the limit counts from the end of reading
  check_solve_flags(f);
  const Instance instance = load_solve_instance(f);
  const double read_time_ms = reading.elapsed_ms();
  SolveRun run = run_solve_on(instance, f, io.err);
  run.extra.push_back({"read_time", format_milliseconds(read_time_ms)});
  if (run.self_check != "ok") {
    io.err << "error: solver " << f.solver << " produced an invalid plan: " << run.self_check << "\n";
  }
  const ResultFile& file = run.file;
  write_text_file(f.output, format_result(file, *instance.grid, run.extra), {f.map, f.scen});
  if (f.verbosity >= 1) {
    io.out << "solver=" << f.solver << " status=" << to_string(run.status) << " soc=" << file.soc
           << " soc_lb=" << file.soc_lb << " makespan=" << file.makespan << " comp_time=" << file.comp_time_ms
           << "ms -> " << f.output << "\n";
  }
  return file.solved ? 0 : 1;
}

}  // namespace

void add_solve_setup_flags(CLI::App& app, SolveFlags& f) {
  app.add_option("--solver", f.solver, "lacam | pibt | pp | lns2")->capture_default_str();
  app.add_option("-t,--time-limit", f.seconds, "time limit in seconds")
      ->capture_default_str()
      ->transform(strict_seconds());
  app.add_option("--mem-limit", f.mem_limit_mb,
                 "memory budget in MB (resident set): stop with status=memory beyond it (0: none)")
      ->capture_default_str()
      ->transform(strict_int(0, 1 << 30));
  add_instance_flags(app, f.seed, f.model);
  app.add_option("-v,--verbose", f.verbosity, "verbosity level (0: silent)")
      ->capture_default_str()
      ->transform(strict_int(0, 9));
  app.add_option("--threads", f.threads, "threads for the distance tables and, with lacam --anytime, a second search thread (default: all cores)")
      ->capture_default_str()
      ->transform(strict_int(1, 1024));
  add_file_flags(app, f.files);
  add_solver_flags(app, f);
}

Action add_solve(CLI::App& app) {
  auto flags = std::make_shared<SolveFlags>();
  SolveFlags& f = *flags;
  app.add_option("-m,--map", f.map, "MovingAI map file")->required();
  app.add_option("-i,--scen", f.scen, "scenario file (MovingAI .scen, optional heading fields)")->required();
  app.add_option("-N,--agents", f.agents, "number of agents (the first N lines)")
      ->required()
      ->transform(strict_int(1, kMaxAgents));
  app.add_option("-o,--output", f.output, "result file")->capture_default_str();
  add_solve_setup_flags(app, f);
  return [flags](Streams io) { return run_solve(*flags, io); };
}

}  // namespace mawpf::cli
