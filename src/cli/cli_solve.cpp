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

namespace {

void add_solver_flags(CLI::App& app, SolveFlags& f) {
  const std::set<std::string> pibt_like = {"pibt", "lacam"};
  auto bind = [&](CLI::Option* opt, std::set<std::string> solvers) { f.solver_flags.push_back({opt, solvers}); };
  // A tunable shown with its default, for `solvers` only.
  auto tunable = [&](CLI::Option* opt, std::set<std::string> solvers) {
    bind(opt->capture_default_str(), std::move(solvers));
  };
  // The tunables of lacam --anytime.
  auto anytime_option = [&](CLI::Option* opt) { tunable(opt, {"lacam"}); };
  app.add_option("--exact-radius", f.params.tables.exact_radius,
                 "distance tables exact up to this many steps from the goal, estimated beyond (0: exact; "
                 "-1: " + std::to_string(f.params.tables.auto_radius) + " when agents x states > 2^" +
                     std::to_string(std::countr_zero(f.params.tables.auto_work)) + ", else exact)")
      ->capture_default_str()
      ->transform(strict_int(-1, 0xFFFE));
  app.add_option("--warm-up-margin", f.params.tables.warm_up_margin,
                 "the table warm-up labels every state within c*_i + this many steps of the goal (0: up to the start)")
      ->capture_default_str()
      ->transform(strict_int(0, 0xFFFE));
  app.add_option("--guided-tables", f.params.tables.guided_tables,
                 "exact distance tables search from the goal towards the start, A* (1), or breadth-first (0); "
                 "same distances")
      ->capture_default_str()
      ->transform(strict_switch());
  app.add_option("--lanes", f.lanes,
                 "capped distance tables follow keep-right lanes in two-lane aisles beyond their exact radius: "
                 "on, off, or auto (on once agents reach 1/16 of the passable cells)")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "on", "off"}));
  app.add_option("--lane-penalty", f.params.tables.lane_penalty,
                 "--lanes: a move against the keep-right lane of a two-lane aisle counts 1 + this many cells")
      ->capture_default_str()
      ->transform(strict_int(0, 64));
  app.add_option("--lane-change-penalty", f.params.tables.lane_change_penalty,
                 "--lanes: a change of lanes in a two-lane aisle counts 1 + this many cells")
      ->capture_default_str()
      ->transform(strict_int(0, 64));
  bind(app.add_flag("--pp-restarts", f.params.pp.restarts,
                    "pp: on failure retry with a random priority order until the time limit"),
       {"pp"});
  tunable(app.add_option("--horizon", f.params.pibt.horizon, "pibt/lacam: horizon L of PIBT for MAWPF")
              ->transform(strict_int(1, 32)),
          pibt_like);
  tunable(app.add_option("--candidate-cache-mb", f.params.pibt.candidate_cache_mb,
                         "pibt/lacam: budget of the cache of candidate paths per start state (MB)")
              ->transform(strict_int(1, 1 << 20)),
          pibt_like);
  bind(app.add_flag("--no-prune", f.no_prune, "pibt/lacam: keep all candidate paths"), pibt_like);
  bind(app.add_flag("--no-division-sort", f.no_division_sort, "pibt/lacam: sort all candidates at once"),
       pibt_like);
  tunable(app.add_option("--sort-k", f.params.pibt.sort_k, "pibt/lacam: K of division sort")
              ->transform(strict_int(1, 1 << 20)),
          pibt_like);
  tunable(app.add_option("--subtree-budget", f.params.pibt.subtree_budget,
                         "pibt/lacam: nested PIBT calls allowed below one top-level call (priority inheritance)")
              ->transform(strict_int(1, 1 << 30)),
          pibt_like);
  tunable(app.add_option("--free-pass-after", f.params.pibt.free_pass_after,
                         "pibt/lacam: rejected candidates after which a call checks whether any is free (0: never)")
              ->transform(strict_int(0, 1 << 30)),
          pibt_like);
  tunable(app.add_option("--push-limit", f.params.pibt.push_limit,
                         "pibt/lacam: a nested PIBT call rejects candidates that push more than this (agents to "
                         "move, counted per step and cell; 0: no limit; -1: 2 for lacam, none for pibt)")
              ->transform(strict_int(-1, 1 << 20)),
          pibt_like);
  tunable(app.add_option("--pibt-variant", f.pibt_variant, "pibt/lacam: multistep (paper) or classic (one step)")
              ->check(CLI::IsMember({"multistep", "classic"})),
          pibt_like);
  tunable(app.add_option("--commit-steps", f.params.lacam.commit_steps,
                         "lacam: configurations Q_1..Q_K of the L generated that a node's first "
                         "expansion commits (constrained expansions commit Q_1; -1: 1 on maps of "
                         "width-one aisles or for L <= Vmax + 2, else 2)")
              ->transform(strict_int(-1, 32)),
          {"lacam"});
  bind(app.add_flag("--macro", f.params.lacam.macro, "lacam: commit all L configurations per expansion"),
       {"lacam"});
  tunable(app.add_option("--parallel-searches", f.params.lacam.parallel_searches,
                         "lacam: searches with seeds of their own on up to --threads threads over capped "
                         "tables; the one that solves after the fewest PIBT calls wins (1: one search; not "
                         "with --anytime)")
              ->transform(strict_int(1, 1024)),
          {"lacam"});
  tunable(app.add_option("--restart-patience", f.params.lacam.initial_patience,
                         "lacam: PIBT calls without a configuration nearer the goals before the search restarts "
                         "from the start (doubles each time)")
              ->transform(strict_int(1, 1 << 30)),
          {"lacam"});
  tunable(app.add_option("--restart-after-descent", f.params.lacam.restart_after_descent,
                         "lacam: the restart patience is at least the PIBT calls from the last "
                         "(re)start to the best node (0|1)")
              ->transform(strict_switch()),
          {"lacam"});
  tunable(app.add_option("--endgame", f.params.lacam.endgame,
                         "lacam: solve the region around the last agents away from their goals on its own (LaCAM, "
                         "then LNS2) every --endgame-patience PIBT calls (1) or not (0)")->transform(strict_switch()),
          {"lacam"});
  tunable(app.add_option("--endgame-max-agents", f.params.lacam.endgame_max_agents,
                         "lacam: agents away from their goals at most for an endgame attempt")
              ->transform(strict_int(1, 1 << 20)),
          {"lacam"});
  tunable(app.add_option("--endgame-max-agents-share", f.params.lacam.endgame_max_agents_share,
                         "lacam: ... or this share of the agents, whichever is more")
              ->transform(strict_double(0.0, 1.0)),
          {"lacam"});
  tunable(app.add_option("--endgame-patience", f.params.lacam.endgame_patience,
                         "lacam: PIBT calls without a configuration nearer the goals before an endgame attempt "
                         "(doubles after each failed one)")
              ->transform(strict_int(1, 1 << 30)),
          {"lacam"});
  tunable(app.add_option("--endgame-max-doublings", f.params.lacam.endgame_max_doublings,
                         "lacam: times the wait between endgame attempts doubles after failed ones at most")
              ->transform(strict_int(0, 40)),
          {"lacam"});
  tunable(app.add_option("--endgame-radius", f.params.lacam.endgame_radius,
                         "lacam: cells around the routes in the endgame's region (x2, x4 on later attempts)")
              ->transform(strict_int(1, 1 << 16)),
          {"lacam"});
  tunable(app.add_option("--endgame-region-agents", f.params.lacam.endgame_max_neighbourhood,
                         "lacam: agents in the endgame's region at most")
              ->transform(strict_int(1, 1 << 20)),
          {"lacam"});
  tunable(app.add_option("--endgame-pibt-calls", f.params.lacam.endgame_pibt_calls,
                         "lacam: PIBT calls of the endgame's LaCAM on one part of the region")
              ->transform(strict_int(1, 1 << 30)),
          {"lacam"});
  tunable(app.add_option("--endgame-iterations", f.params.lacam.endgame_iterations,
                         "lacam: LNS2 iterations on one part of the region (after LaCAM)")
              ->transform(strict_int(1, 1 << 30)),
          {"lacam"});
  tunable(app.add_option("--endgame-wide-budget", f.params.lacam.endgame_wide_budget,
                         "lacam: expansions of an endgame search before it takes an arrival bound (LNS2's wide budget)")
              ->transform(strict_int(0, 1 << 30)),
          {"lacam"});
  bind(app.add_flag("--anytime", f.params.lacam.anytime,
                    "lacam: after the first solution, improve sum-of-costs until the time limit"),
       {"lacam"});
  anytime_option(app.add_option("--anytime-mode", f.anytime_mode,
                                "lacam --anytime: star (LaCAM*), refine (LNS on the plan) or both")
                     ->check(CLI::IsMember({"star", "refine", "both"})));
  anytime_option(app.add_option("--anytime-iterations", f.params.lacam.anytime_iterations,
                                "lacam --anytime: stop after this many rounds (0: at the time limit)")
                     ->transform(strict_int(0, 1 << 30)));
  anytime_option(app.add_option("--refine-neighbor-size", f.params.lacam.refine_neighbor_size,
                                "lacam --anytime: agents replanned per refinement iteration")
                     ->transform(strict_int(1, 1 << 20)));
  anytime_option(app.add_option("--refine-slack", f.params.lacam.refine_slack,
                                "lacam --anytime: steps a replanned agent may lose (-1: any)")
                     ->transform(strict_int(-1, 1 << 20)));
  anytime_option(app.add_option("--anytime-star-share", f.params.lacam.star_share,
                                "lacam --anytime: share of the time for LaCAM* when bounded by time")
                     ->transform(strict_double(0.0, 1.0)));
  anytime_option(app.add_option("--anytime-portfolio", f.params.lacam.portfolio,
                                "lacam --anytime: LNS2 races LaCAM for the first plan on a second thread (1) or not (0)")->transform(strict_switch()));
  anytime_option(app.add_option("--refine-parallel", f.params.lacam.parallel_refine,
                                "lacam --anytime: a second refiner on a second thread, bounded by time (1) or not (0)")->transform(strict_switch()));
  anytime_option(app.add_option("--refine-shared", f.params.lacam.refine_shared,
                                "lacam --anytime: the two refiners share one plan through a log of changes (1) "
                                "or exchange plans after each epoch (0)")->transform(strict_switch()));
  anytime_option(app.add_option("--refine-lazy-tables", f.params.lacam.refine_lazy_tables,
                                "lacam --anytime: the refiners' exact tables (when the run's are capped) are built as "
                                "each is needed (1) or all first (0)")->transform(strict_switch()));
  anytime_option(app.add_option("--refine-table-builder", f.params.lacam.refine_table_builder,
                                "lacam --anytime: with --refine-lazy-tables, a second thread builds those tables "
                                "(1) or the refiner builds each as it needs it (0)")->transform(strict_switch()));
  anytime_option(app.add_option("--refine-bound-tables", f.params.lacam.refine_bound_tables,
                                "lacam --anytime: with --refine-table-builder, an agent whose exact table is not built "
                                "yet is searched with a capped table and a kinematic bound beyond (1), or its table "
                                "is built or waited for (0)")->transform(strict_switch()));
  anytime_option(app.add_option("--refine-busy-share", f.params.lacam.refine_busy_share,
                                "lacam --anytime: pause the second refiner after an epoch in which the main thread "
                                "got less than this share of a core (0: never)")
                     ->transform(strict_double(0.0, 1.0)));
  anytime_option(app.add_option("--refine-epoch-ms", f.params.lacam.refine_epoch_ms,
                                "lacam --anytime: ms between the two refiners' exchanges of plans (--refine-parallel)")
                     ->transform(strict_double(1.0, 1e6)));
  anytime_option(app.add_option("--refine-wait-jumps", f.params.lacam.refine_wait_jumps,
                                "lacam --anytime: SIPP-like wait jumps on the hold-time plateau (1) or not (0)")->transform(strict_switch()));
  anytime_option(app.add_option("--refine-cap-growth", f.params.lacam.refine_cap_growth,
                                "lacam --anytime: factor up to which stagnation raises the expansion cap (1: off)")
                     ->transform(strict_int(1, 1 << 20)));
  anytime_option(app.add_option("--refine-anneal", f.params.lacam.refine_anneal,
                                "lacam --anytime: mean of the random SoC increase an iteration may make (0: none)")
                     ->transform(strict_double(0.0, 1000.0)));
  anytime_option(app.add_option("--refine-size-levels", f.params.lacam.refine_size_levels,
                                "lacam --anytime: neighbourhood sizes N*2^k (k < levels) chosen adaptively (1: N only)")
                     ->transform(strict_int(1, 8)));
  anytime_option(app.add_option("--refine-kind-share", f.params.lacam.refine_kind_share,
                                "lacam --anytime: least probability of each neighbourhood kind (0: by weight only)")
                     ->transform(strict_double(0.0, 0.25)));
  anytime_option(app.add_option("--refine-repeat-seed", f.params.lacam.refine_repeat_seed,
                                "lacam --anytime: after a gain, the same seed again (1) or the next delayed agent (0)")->transform(strict_switch()));
  anytime_option(app.add_option("--refine-skip-unchanged", f.params.lacam.refine_skip_unchanged,
                                "lacam --anytime: end an iteration when the seed keeps its old path (1) or not (0)")->transform(strict_switch()));
  anytime_option(app.add_option("--refine-blockers", f.params.lacam.refine_blockers,
                                "lacam --anytime: neighbourhoods of the agents blocking the seed's cheaper path (1) or not (0)")->transform(strict_switch()));
  anytime_option(app.add_option("--refine-blockers-max", f.params.lacam.refine_blockers_max,
                                "lacam --anytime: agents in a blockers neighbourhood at most, the seed included")
                     ->transform(strict_int(1, 1 << 20)));
  anytime_option(app.add_option("--refine-weight", f.params.lacam.refine_weight,
                                "lacam --anytime: weight w of the replanning A* (order g + w h; 1: plain A*)")
                     ->transform(strict_double(1.0, 100.0)));
  anytime_option(app.add_option("--refine-max-expansions", f.params.lacam.refine_max_expansions,
                                "lacam --anytime: expansions of one replanning search (0: no cap)")
                     ->transform(strict_int(0, 1LL << 40)));
  tunable(app.add_option("--neighborhood", f.neighborhood,
                         "lns2: destroy heuristic of the repair phase (adaptive = LNS2 weights)")
              ->check(CLI::IsMember({"adaptive", "collision", "randomwalk", "random"})),
          {"lns2"});
  tunable(app.add_option("--neighbor-size", f.params.lns2.neighbor_size, "lns2: agents replanned per iteration")
              ->transform(strict_int(1, 1 << 20)),
          {"lns2"});
  bind(app.add_flag("--refine", f.params.lns2.refine,
                    "lns2: after the first solution, improve sum-of-costs until the time limit"),
       {"lns2"});
}

}  // namespace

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
