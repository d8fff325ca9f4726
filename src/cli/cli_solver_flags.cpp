// `mawpf solve`'s solver flags, one function per solver or part: each flag is
// bound to the solvers it belongs to (check_solve_flags rejects it for another).
#include <bit>
#include <set>
#include <string>
#include <utility>

#include "cli/cli_numbers.hpp"
#include "cli/cli_solve.hpp"

namespace mawpf::cli {

namespace {

const std::set<std::string> pibt_like = {"pibt", "lacam"};

void bind_to(SolveFlags& f, CLI::Option* opt, std::set<std::string> solvers) {
  f.solver_flags.push_back({opt, std::move(solvers)});
}

// A tunable shown with its default, for `solvers` only.
void tunable_for(SolveFlags& f, CLI::Option* opt, std::set<std::string> solvers) {
  bind_to(f, opt->capture_default_str(), std::move(solvers));
}

// Registers a tunable of lacam --anytime (lacam only).
auto anytime_option_for(SolveFlags& f) {
  return [&f](CLI::Option* opt) { tunable_for(f, opt, {"lacam"}); };
}

// The distance tables (every solver).
void add_table_flags(CLI::App& app, SolveFlags& f) {
  app.add_option(
         "--exact-radius", f.params.tables.exact_radius,
         "distance tables exact up to this many steps from the goal, estimated beyond (0: exact; "
         "-1: " +
             std::to_string(f.params.tables.auto_radius) + " when agents x states > 2^" +
             std::to_string(std::countr_zero(f.params.tables.auto_work)) + ", else exact)")
      ->capture_default_str()
      ->transform(strict_int(-1, 0xFFFE));
  app.add_option("--warm-up-margin", f.params.tables.warm_up_margin,
                 "the table warm-up labels every state within c*_i + this many steps of the goal "
                 "(0: up to the start)")
      ->capture_default_str()
      ->transform(strict_int(0, 0xFFFE));
  app.add_option("--guided-tables", f.params.tables.guided_tables,
                 "exact distance tables search from the goal towards the start, A* (1), or "
                 "breadth-first (0); "
                 "same distances")
      ->capture_default_str()
      ->transform(strict_switch());
  app.add_option("--lanes", f.lanes,
                 "capped distance tables follow keep-right lanes in two-lane aisles beyond their "
                 "exact radius: "
                 "on, off, or auto (on once agents reach 1/16 of the passable cells)")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "on", "off"}));
  app.add_option("--lane-penalty", f.params.tables.lane_penalty,
                 "--lanes: a move against the keep-right lane of a two-lane aisle counts 1 + this "
                 "many cells")
      ->capture_default_str()
      ->transform(strict_int(0, 64));
  app.add_option("--lane-change-penalty", f.params.tables.lane_change_penalty,
                 "--lanes: a change of lanes in a two-lane aisle counts 1 + this many cells")
      ->capture_default_str()
      ->transform(strict_int(0, 64));
}

// PP.
void add_pp_flags(CLI::App& app, SolveFlags& f) {
  bind_to(f,
          app.add_flag("--pp-restarts", f.params.pp.restarts,
                       "pp: on failure retry with a random priority order until the time limit"),
          {"pp"});
}

// PIBT, also LaCAM's generator.
void add_pibt_flags(CLI::App& app, SolveFlags& f) {
  tunable_for(
      f,
      app.add_option("--horizon", f.params.pibt.horizon, "pibt/lacam: horizon L of PIBT for MAWPF")
          ->transform(strict_int(1, 32)),
      pibt_like);
  tunable_for(
      f,
      app.add_option("--candidate-cache-mb", f.params.pibt.candidate_cache_mb,
                     "pibt/lacam: budget of the cache of candidate paths per start state (MB)")
          ->transform(strict_int(1, 1 << 20)),
      pibt_like);
  bind_to(f, app.add_flag("--no-prune", f.no_prune, "pibt/lacam: keep all candidate paths"),
          pibt_like);
  bind_to(f,
          app.add_flag("--no-division-sort", f.no_division_sort,
                       "pibt/lacam: sort all candidates at once"),
          pibt_like);
  tunable_for(f,
              app.add_option("--sort-k", f.params.pibt.sort_k, "pibt/lacam: K of division sort")
                  ->transform(strict_int(1, 1 << 20)),
              pibt_like);
  tunable_for(f,
              app.add_option("--subtree-budget", f.params.pibt.subtree_budget,
                             "pibt/lacam: nested PIBT calls allowed below one top-level call "
                             "(priority inheritance)")
                  ->transform(strict_int(1, 1 << 30)),
              pibt_like);
  tunable_for(f,
              app.add_option("--free-pass-after", f.params.pibt.free_pass_after,
                             "pibt/lacam: rejected candidates after which a call checks whether "
                             "any is free (0: never)")
                  ->transform(strict_int(0, 1 << 30)),
              pibt_like);
  tunable_for(f,
              app.add_option("--best-first", f.params.pibt.best_first,
                             "pibt/lacam: with exact distance tables, take each call's free "
                             "candidates group by group from a best-first search (1) or rank the "
                             "full cached set (0)")
                  ->transform(strict_switch()),
              pibt_like);
  tunable_for(f,
              app.add_option("--best-first-switch-ratio", f.params.pibt.best_first_switch_ratio,
                             "pibt/lacam: back to the full set once PIBT calls per top-level call "
                             "exceed this (deep priority inheritance)")
                  ->transform(strict_double(1.0, 1e9)),
              pibt_like);
  tunable_for(f,
              app.add_option("--best-first-switch-after", f.params.pibt.best_first_switch_after,
                             "pibt/lacam: top-level PIBT calls before that rule applies")
                  ->transform(strict_int(0, 1 << 30)),
              pibt_like);
  tunable_for(
      f,
      app.add_option(
             "--push-limit", f.params.pibt.push_limit,
             "pibt/lacam: a nested PIBT call rejects candidates that push more than this "
             "(agents to move, counted per step and cell; 0: no limit; -1: 2 for lacam, none "
             "for pibt)")
          ->transform(strict_int(-1, 1 << 20)),
      pibt_like);
  tunable_for(f,
              app.add_option("--pibt-variant", f.pibt_variant,
                             "pibt/lacam: multistep (paper) or classic (one step)")
                  ->check(CLI::IsMember({"multistep", "classic"})),
              pibt_like);
}

// LaCAM: the search and its restarts.
void add_lacam_flags(CLI::App& app, SolveFlags& f) {
  tunable_for(
      f,
      app.add_option("--commit-steps", f.params.lacam.commit_steps,
                     "lacam: configurations Q_1..Q_K of the L generated that a node's first "
                     "expansion commits (constrained expansions commit Q_1; -1: 1 on maps of "
                     "width-one aisles or for L <= Vmax + 2, else 2)")
          ->transform(strict_int(-1, 32)),
      {"lacam"});
  tunable_for(f,
              app.add_option("--far-commit-steps", f.params.lacam.far_commit_steps,
                             "lacam: ... while more than --far-commit-share of the node's agents are away "
                             "from their goals (0: never; -1: L - Vmax from --far-commit-min-agents agents on, "
                             "except on width-one aisles)")
                  ->transform(strict_int(-1, 32)),
              {"lacam"});
  tunable_for(f,
              app.add_option("--far-commit-share", f.params.lacam.far_commit_share,
                             "lacam: share of the agents away from their goals above which --far-commit-steps applies")
                  ->transform(strict_double(0.0, 1.0)),
              {"lacam"});
  tunable_for(f,
              app.add_option("--far-commit-min-agents", f.params.lacam.far_commit_min_agents,
                             "lacam: agents at least for --far-commit-steps -1 (auto) to apply")
                  ->transform(strict_int(1, 1 << 24)),
              {"lacam"});
  bind_to(f,
          app.add_flag("--macro", f.params.lacam.macro,
                       "lacam: commit all L configurations per expansion"),
          {"lacam"});
  tunable_for(
      f,
      app.add_option(
             "--parallel-searches", f.params.lacam.parallel_searches,
             "lacam: searches with seeds of their own on up to --threads threads over capped "
             "tables; the one that solves after the fewest PIBT calls wins (1: one search; not "
             "with --anytime)")
          ->transform(strict_int(1, 1024)),
      {"lacam"});
  tunable_for(f,
              app.add_option("--restart-patience", f.params.lacam.initial_patience,
                             "lacam: PIBT calls without a configuration nearer the goals before "
                             "the search restarts "
                             "from the start (doubles each time)")
                  ->transform(strict_int(1, 1 << 30)),
              {"lacam"});
  tunable_for(f,
              app.add_option("--restart-after-descent", f.params.lacam.restart_after_descent,
                             "lacam: the restart patience is at least the PIBT calls from the last "
                             "(re)start to the best node (0|1)")
                  ->transform(strict_switch()),
              {"lacam"});
}

// LaCAM's endgame.
void add_endgame_flags(CLI::App& app, SolveFlags& f) {
  tunable_for(f,
              app.add_option("--endgame", f.params.lacam.endgame,
                             "lacam: solve the region around the last agents away from their goals "
                             "on its own (LaCAM, "
                             "then LNS2) every --endgame-patience PIBT calls (1) or not (0)")
                  ->transform(strict_switch()),
              {"lacam"});
  tunable_for(f,
              app.add_option("--endgame-max-agents", f.params.lacam.endgame_max_agents,
                             "lacam: agents away from their goals at most for an endgame attempt")
                  ->transform(strict_int(1, 1 << 20)),
              {"lacam"});
  tunable_for(f,
              app.add_option("--endgame-max-agents-share", f.params.lacam.endgame_max_agents_share,
                             "lacam: ... or this share of the agents, whichever is more")
                  ->transform(strict_double(0.0, 1.0)),
              {"lacam"});
  tunable_for(
      f,
      app.add_option(
             "--endgame-patience", f.params.lacam.endgame_patience,
             "lacam: PIBT calls without a configuration nearer the goals before an endgame attempt "
             "(doubles after each failed one)")
          ->transform(strict_int(1, 1 << 30)),
      {"lacam"});
  tunable_for(
      f,
      app.add_option(
             "--endgame-max-doublings", f.params.lacam.endgame_max_doublings,
             "lacam: times the wait between endgame attempts doubles after failed ones at most")
          ->transform(strict_int(0, 40)),
      {"lacam"});
  tunable_for(
      f,
      app.add_option(
             "--endgame-radius", f.params.lacam.endgame_radius,
             "lacam: cells around the routes in the endgame's region (x2, x4 on later attempts)")
          ->transform(strict_int(1, 1 << 16)),
      {"lacam"});
  tunable_for(f,
              app.add_option("--endgame-region-agents", f.params.lacam.endgame_max_neighbourhood,
                             "lacam: agents in the endgame's region at most")
                  ->transform(strict_int(1, 1 << 20)),
              {"lacam"});
  tunable_for(f,
              app.add_option("--endgame-pibt-calls", f.params.lacam.endgame_pibt_calls,
                             "lacam: PIBT calls of the endgame's LaCAM on one part of the region")
                  ->transform(strict_int(1, 1 << 30)),
              {"lacam"});
  tunable_for(f,
              app.add_option("--endgame-iterations", f.params.lacam.endgame_iterations,
                             "lacam: LNS2 iterations on one part of the region (after LaCAM)")
                  ->transform(strict_int(1, 1 << 30)),
              {"lacam"});
  tunable_for(f,
              app.add_option("--endgame-wide-budget", f.params.lacam.endgame_wide_budget,
                             "lacam: expansions of an endgame search before it takes an arrival "
                             "bound (LNS2's wide budget)")
                  ->transform(strict_int(0, 1 << 30)),
              {"lacam"});
}

// lacam --anytime.
void add_anytime_flags(CLI::App& app, SolveFlags& f) {
  const auto anytime_option = anytime_option_for(f);
  bind_to(
      f,
      app.add_flag("--anytime", f.params.lacam.anytime,
                   "lacam: after the first solution, improve sum-of-costs until the time limit"),
      {"lacam"});
  anytime_option(app.add_option("--anytime-mode", f.anytime_mode,
                                "lacam --anytime: star (LaCAM*), refine (LNS on the plan) or both")
                     ->check(CLI::IsMember({"star", "refine", "both"})));
  anytime_option(
      app.add_option("--anytime-iterations", f.params.lacam.anytime_iterations,
                     "lacam --anytime: stop after this many rounds (0: at the time limit)")
          ->transform(strict_int(0, 1 << 30)));
  anytime_option(app.add_option("--refine-neighbor-size", f.params.lacam.refine_neighbor_size,
                                "lacam --anytime: agents replanned per refinement iteration")
                     ->transform(strict_int(1, 1 << 20)));
  anytime_option(app.add_option("--refine-slack", f.params.lacam.refine_slack,
                                "lacam --anytime: steps a replanned agent may lose (-1: any)")
                     ->transform(strict_int(-1, 1 << 20)));
  anytime_option(
      app.add_option("--anytime-star-share", f.params.lacam.star_share,
                     "lacam --anytime: share of the time for LaCAM* when bounded by time")
          ->transform(strict_double(0.0, 1.0)));
  anytime_option(app.add_option("--anytime-portfolio", f.params.lacam.portfolio,
                                "lacam --anytime: LNS2 races LaCAM for the first plan on a second "
                                "thread (1) or not (0)")
                     ->transform(strict_switch()));
  anytime_option(
      app.add_option(
             "--refine-parallel", f.params.lacam.parallel_refine,
             "lacam --anytime: a second refiner on a second thread, bounded by time (1) or not (0)")
          ->transform(strict_switch()));
  anytime_option(
      app.add_option(
             "--refine-shared", f.params.lacam.refine_shared,
             "lacam --anytime: the two refiners share one plan through a log of changes (1) "
             "or exchange plans after each epoch (0)")
          ->transform(strict_switch()));
}

// lacam --anytime: the refiners' tables and threads.
void add_refiner_flags(CLI::App& app, SolveFlags& f) {
  const auto anytime_option = anytime_option_for(f);
  anytime_option(
      app.add_option(
             "--refine-lazy-tables", f.params.lacam.refine_lazy_tables,
             "lacam --anytime: the refiners' exact tables (when the run's are capped) are built as "
             "each is needed (1) or all first (0)")
          ->transform(strict_switch()));
  anytime_option(
      app.add_option(
             "--refine-table-builder", f.params.lacam.refine_table_builder,
             "lacam --anytime: with --refine-lazy-tables, a second thread builds those tables "
             "(1) or the refiner builds each as it needs it (0)")
          ->transform(strict_switch()));
  anytime_option(
      app.add_option(
             "--refine-bound-tables", f.params.lacam.refine_bound_tables,
             "lacam --anytime: with --refine-table-builder, an agent whose exact table is "
             "not built yet is searched with a capped table and a kinematic bound beyond (1), "
             "or its table is built or waited for (0)")
          ->transform(strict_switch()));
  anytime_option(
      app.add_option(
             "--refine-busy-share", f.params.lacam.refine_busy_share,
             "lacam --anytime: pause the second refiner after an epoch in which the main thread "
             "got less than this share of a core (0: never)")
          ->transform(strict_double(0.0, 1.0)));
  anytime_option(
      app.add_option(
             "--refine-epoch-ms", f.params.lacam.refine_epoch_ms,
             "lacam --anytime: ms between the two refiners' exchanges of plans (--refine-parallel)")
          ->transform(strict_double(1.0, 1e6)));
}

// lacam --anytime: the refiners' neighbourhoods and replanning searches.
void add_refine_search_flags(CLI::App& app, SolveFlags& f) {
  const auto anytime_option = anytime_option_for(f);
  anytime_option(
      app.add_option(
             "--refine-wait-jumps", f.params.lacam.refine_wait_jumps,
             "lacam --anytime: SIPP-like wait jumps on the hold-time plateau (1) or not (0)")
          ->transform(strict_switch()));
  anytime_option(
      app.add_option(
             "--refine-cap-growth", f.params.lacam.refine_cap_growth,
             "lacam --anytime: factor up to which stagnation raises the expansion cap (1: off)")
          ->transform(strict_int(1, 1 << 20)));
  anytime_option(
      app.add_option(
             "--refine-anneal", f.params.lacam.refine_anneal,
             "lacam --anytime: mean of the random SoC increase an iteration may make (0: none)")
          ->transform(strict_double(0.0, 1000.0)));
  anytime_option(app.add_option("--refine-size-levels", f.params.lacam.refine_size_levels,
                                "lacam --anytime: neighbourhood sizes N*2^k (k < levels) chosen "
                                "adaptively (1: N only)")
                     ->transform(strict_int(1, 8)));
  anytime_option(
      app.add_option(
             "--refine-kind-share", f.params.lacam.refine_kind_share,
             "lacam --anytime: least probability of each neighbourhood kind (0: by weight only)")
          ->transform(strict_double(0.0, 0.25)));
  anytime_option(
      app.add_option(
             "--refine-repeat-seed", f.params.lacam.refine_repeat_seed,
             "lacam --anytime: after a gain, the same seed again (1) or the next delayed agent (0)")
          ->transform(strict_switch()));
  anytime_option(
      app.add_option(
             "--refine-skip-unchanged", f.params.lacam.refine_skip_unchanged,
             "lacam --anytime: end an iteration when the seed keeps its old path (1) or not (0)")
          ->transform(strict_switch()));
  anytime_option(app.add_option("--refine-blockers", f.params.lacam.refine_blockers,
                                "lacam --anytime: neighbourhoods of the agents blocking the seed's "
                                "cheaper path (1) or not (0)")
                     ->transform(strict_switch()));
  anytime_option(
      app.add_option(
             "--refine-blockers-max", f.params.lacam.refine_blockers_max,
             "lacam --anytime: agents in a blockers neighbourhood at most, the seed included")
          ->transform(strict_int(1, 1 << 20)));
  anytime_option(
      app.add_option("--refine-weight", f.params.lacam.refine_weight,
                     "lacam --anytime: weight w of the replanning A* (order g + w h; 1: plain A*)")
          ->transform(strict_double(1.0, 100.0)));
  anytime_option(app.add_option("--refine-max-expansions", f.params.lacam.refine_max_expansions,
                                "lacam --anytime: expansions of one replanning search (0: no cap)")
                     ->transform(strict_int(0, 1LL << 40)));
}

// LNS2.
void add_lns2_flags(CLI::App& app, SolveFlags& f) {
  tunable_for(
      f,
      app.add_option("--neighborhood", f.neighborhood,
                     "lns2: destroy heuristic of the repair phase (adaptive = LNS2 weights)")
          ->check(CLI::IsMember({"adaptive", "collision", "randomwalk", "random"})),
      {"lns2"});
  tunable_for(f,
              app.add_option("--neighbor-size", f.params.lns2.neighbor_size,
                             "lns2: agents replanned per iteration")
                  ->transform(strict_int(1, 1 << 20)),
              {"lns2"});
  bind_to(f,
          app.add_flag("--refine", f.params.lns2.refine,
                       "lns2: after the first solution, improve sum-of-costs until the time limit"),
          {"lns2"});
}

}  // namespace

void add_solver_flags(CLI::App& app, SolveFlags& f) {
  add_table_flags(app, f);
  add_pp_flags(app, f);
  add_pibt_flags(app, f);
  add_lacam_flags(app, f);
  add_endgame_flags(app, f);
  add_anytime_flags(app, f);
  add_refiner_flags(app, f);
  add_refine_search_flags(app, f);
  add_lns2_flags(app, f);
}

}  // namespace mawpf::cli
