#pragma once
// Per-solver parameters. Each default is written here once; the CLI binds its
// flags to these fields and prints these values as its defaults.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace mawpf {

struct PpParams {
  // Agents are planned in decreasing order of c*_i (ties: lower index first).
  // With `restarts`, a failed order is replaced by a random one (from the
  // solver's seeded generator) until the deadline.
  bool restarts = false;
};

enum class PibtVariant : std::uint8_t { kMultiStep, kClassic };
// "multistep" | "classic", the CLI's names.
std::string to_string(PibtVariant variant);
std::optional<PibtVariant> parse_pibt_variant(std::string_view name);

// Destroy heuristic of LNS2's repair phase: the adaptive choice among the
// three (LNS2's weights), or one of them alone.
enum class Lns2Neighborhood : std::uint8_t { kAdaptive, kCollision, kRandomWalk, kRandom };
// "adaptive" | "collision" | "randomwalk" | "random", the CLI's names.
std::string to_string(Lns2Neighborhood neighborhood);
std::optional<Lns2Neighborhood> parse_lns2_neighborhood(std::string_view name);

struct PibtParams {
  int horizon = 6;          // L: steps of each candidate horizon path
  bool prune = true;        // keep one candidate per (first, last) state pair
  bool division_sort = true;
  int sort_k = 16;          // K of division sort
  PibtVariant variant = PibtVariant::kMultiStep;
  // Nested PIBT calls allowed below one top-level call of a generation; past
  // it, further inheritance in that subtree fails at once. Bounds the cost of
  // the backtracking search with undo (exponential in the worst case) and
  // rarely binds: on random-64-64-20 with 200 agents 87% of all calls come
  // from subtrees of at most 1000 calls (--subtree-budget).
  long long subtree_budget = 1000;
  // After this many candidates of one call were rejected, one pass over the
  // call's candidate tree decides whether any candidate is free at all, and
  // the call fails at once if none is: a third of the calls fail, and they
  // used to try every candidate (96% of all tries, warehouse-20-40-10-2-2,
  // 2,000 agents). Successful calls take about 4 tries. 0: never.
  int free_pass_after = 8;
  // Where the agent's distance table is exact (no exact radius), a call
  // takes its free candidates group by group from a best-first search over
  // its paths (pibt::BestFirstCandidates) instead of ranking the full cached
  // set and checking it candidate by candidate (free_pass_after does not
  // apply: the search gives free candidates only). Needs prune and
  // division_sort. --best-first 0|1.
  bool best_first = true;
  // The generator goes back to the full set for good once its PIBT calls
  // exceed this many per top-level call (deep priority inheritance), checked
  // after each generation from best_first_switch_after top-level calls on
  // (docs/decisions.md, "Best-first candidates").
  double best_first_switch_ratio = 4.0;
  long long best_first_switch_after = 2000;
  // A nested call (priority inheritance) rejects a candidate whose path
  // pushes more than this: the unplanned agents it would make move, counted
  // once per step and cell of the path they touch (Generator::pushes_too_much;
  // top-level calls have no limit; 0: no limit). Bounds the branching of the
  // inheritance tree in dense crowds. -1 (auto): 2 under LaCAM, whose search
  // backtracks over what the limit costs, none for rolling-horizon PIBT and
  // lifelong, which do not (push_limit_for; docs/decisions.md, "The push limit").
  int push_limit = -1;
  // Budget of the cache of candidate paths per start state (HorizonPaths);
  // the oldest entries are dropped beyond it.
  int candidate_cache_mb = 16;
  // Nested PIBT calls allowed in one whole generation (all top-level calls
  // together; each top-level call gets min(subtree_budget, what is left)); 0:
  // no limit. Deterministic, unlike a time budget. The lifelong planner sets
  // it from LifelongParams::step_calls (docs/decisions.md).
  long long step_call_budget = 0;
  // A rolling-horizon PIBT run gives up (failed) after this many committed
  // steps. Not a CLI flag.
  long long max_steps = 100000;
};

// What --anytime does after LaCAM's first solution (src/solvers/lacam/anytime.hpp).
enum class AnytimeMode : std::uint8_t { kStar, kRefine, kBoth };
std::string to_string(AnytimeMode mode);  // "star" | "refine" | "both"
std::optional<AnytimeMode> parse_anytime_mode(std::string_view name);

// `params` with push_limit resolved: auto (-1) becomes 2 for a generator
// under LaCAM's search (`lacam`) and 0 (none) elsewhere.
PibtParams push_limit_for(PibtParams params, bool lacam);
// LacamParams::commit_steps with auto (-1) resolved for a map whose
// Grid::corridor_share() is `corridor_share`, PIBT's horizon L and the
// model's Vmax: 1 on width-one aisles, else 2 where the committed steps leave
// more than Vmax + 1 of the L (so that the rest of the plan covers braking;
// L = 6 with K = 4 and L = 3 with K = 2 failed most generations), else 1.
int resolved_commit_steps(int commit_steps, double corridor_share, int horizon, int vmax);
struct LacamParams;
// LacamParams::far_commit_steps with auto (-1) resolved for `agents` agents
// on that map: L - Vmax (the most that still leaves the rest of the plan to
// cover braking) from far_commit_min_agents agents on, never below
// `near_commit_steps` (resolved_commit_steps); 0 (off) for smaller fleets
// and on maps of width-one aisles.
int resolved_far_commit_steps(const LacamParams& params, int agents, double corridor_share, int horizon,
                              int vmax, int near_commit_steps);

struct LacamParams {
  bool macro = false;  // commit all L configurations per expansion instead of one
  // Configurations of the L generated that a node's first (unconstrained)
  // expansion commits as one edge, Q_1..Q_K (clipped to L); the expansions
  // under constraints commit Q_1 only, as in the paper. PIBT's paths are
  // collision-free beyond Q_1, and committing two steps halves the generator
  // calls on a dense warehouse (docs/decisions.md, "Commit steps"); all L
  // (--macro) fails, because the stop paths from Q_L may collide. -1 (auto):
  // 1 on maps whose passable cells are more than kCorridorShare one-cell
  // corridors (width-one aisles, where two steps lost runs) and for short
  // horizons, else 2 (resolved_commit_steps).
  int commit_steps = -1;
  static constexpr double kCorridorShare = 0.25;
  // A large fleet's bulk transport: while more than far_commit_share of the
  // agents of the node being expanded are away from their goal states, its
  // first expansion commits far_commit_steps configurations instead. At
  // 6,000 agents on warehouse-20-40-10-2-2 that got 1.6-2.3 times as many
  // agents home within 60 s; at 2,000 and 4,000 agents it lost as many runs
  // as it won (the end of a run jams more often), hence the fleet size
  // (docs/decisions.md, "Far commit steps"). -1 (auto):
  // resolved_far_commit_steps; 0: off.
  int far_commit_steps = -1;
  double far_commit_share = 0.5;
  int far_commit_min_agents = 5000;
  // Parallel searches (src/solvers/lacam/parallel_searches.hpp): up to this
  // many LaCAM searches with seeds of their own, one per thread (--threads),
  // over the same tables; the one that solves after the fewest PIBT calls
  // wins, ties to the lower index, so a seed gives one plan per --threads.
  // Only with capped tables (large fleets, where runs jam by chance) and
  // without --anytime. 1: one search.
  int parallel_searches = 2;
  // ... and only on state graphs of at most this many states: each search has
  // a candidate generator of its own, about 90 bytes per state of the graph
  // (the live-successor graph, its scratch, the candidate cache). On a
  // 1000 x 1000 map (12.8 M states) with 2,000 agents a second search took
  // peak RSS from 3.2 to 4.4 GB; warehouse-20-40-10-2-2 has 620,096.
  std::size_t parallel_searches_max_states = std::size_t{1} << 22;
  // Work (PIBT calls, deterministic unlike time) without a new node of
  // smaller h before the first restart; it doubles after each restart.
  // About half a second of generator work here (--restart-patience). 150,000
  // since the endgame (300,000 before; docs/decisions.md, "The endgame").
  long long initial_patience = 150000;
  // The patience is also at least the PIBT calls the search spent from its
  // last (re)start to its best node: what the restart throws away
  // (docs/decisions.md, "Restart after the descent").
  bool restart_after_descent = false;
  // After the first solution, improve SoC until the deadline (or anytime_iterations).
  bool anytime = false;
  AnytimeMode anytime_mode = AnytimeMode::kBoth;
  // Anytime rounds (one refinement iteration and/or star_quantum LaCAM*
  // iterations each); 0: until the deadline. Makes anytime runs reproducible.
  int anytime_iterations = 0;
  int star_quantum = 16;          // LaCAM* high-level iterations per anytime round
  // Bounded by time (anytime_iterations 0), LaCAM* runs only while its share of
  // the anytime phase's time is at most this (refinement gets the rest). 0.02
  // since anytime4: at 0.1 it made no improvement in the combined mode.
  double star_share = 0.02;
  int refine_neighbor_size = 2;   // agents replanned per refinement iteration (2 > 4 > 8 measured)
  // Sizes N * 2^k (k < levels) chosen per iteration by adaptive weights (SoC
  // gained per 1,000 expansions); 1: always refine_neighbor_size.
  int refine_size_levels = 1;
  // Expansions of one replanning search before it gives up (0: none). Where
  // another agent crosses a goal late, the hold time flattens f and proving a
  // path optimal means expanding the whole space-time volume before it.
  std::int64_t refine_max_expansions = 8000;
  // A seed whose neighbourhood hit the cap gets 4 times the cap next time, up
  // to this factor; a neighbourhood within the cap resets it (1: fixed cap).
  int refine_cap_growth = 32;
  // A replanned agent may end at most this much later than before (< 0: any
  // amount the neighbourhood's SoC allows); small values fail hopeless searches early.
  int refine_slack = -1;
  bool refine_wait_jumps = true;  // SIPP-like waits on the hold-time plateau (space_time_astar.hpp)
  double refine_weight = 3.0;  // weighted A* in refinement (1: plain A*; 3 ~ 5 > 2 > 1.5 > 1 measured)
  // Threshold acceptance: an iteration may make SoC worse by a random amount,
  // exponentially distributed with this mean (floored; 0: never worse). The
  // best plan is kept aside, so a worse current plan is never returned.
  double refine_anneal = 0.5;
  double refine_reaction = 0.01;  // adaptive neighbourhood weights, as Lns2Params
  double refine_kind_share = 0.0;  // least probability of each neighbourhood kind
  bool refine_repeat_seed = false;  // a seed whose neighbourhood gained is the next seed too
  // End an iteration when the seed, replanned first, is back on its old path.
  bool refine_skip_unchanged = false;
  double refine_decay = 0.01;
  // The "blockers" neighbourhood kind: the seed's path of fewest collisions
  // among those cheaper than its current one (soft A*, at most
  // refine_max_expansions), and the agents it meets, at most
  // refine_blockers_max members in all; the seed takes that path, the others
  // are replanned around it. false: the four kinds before it.
  bool refine_blockers = true;
  int refine_blockers_max = 16;  // 16 ~ 32 > 8 > 4 measured (empty-32-32, 200 agents)
  // --anytime bounded by time, with threads >= 2: LNS2's first plan (soft PP
  // and repair, src/solvers/lacam/portfolio.hpp) races LaCAM's on a second
  // thread, and the first plan found goes to the anytime phase. It wins on
  // narrow maps (warehouse-10-20-10-2-1, 50 agents: LNS2 5/5 in 1.1 s, LaCAM
  // 14/25 in 10 s). Only where agents x states <= portfolio_max_work, as
  // LNS2 builds tables of its own (1.125 bytes per state: 72 MB at 2^26).
  bool portfolio = true;
  std::size_t portfolio_max_work = std::size_t{1} << 26;
  // LNS2 starts this long after the run (at most a fifth of the time limit):
  // where LaCAM finds its plan sooner (random-64-64-20, empty-32-32: ~0.5 s)
  // the race costs it nothing (started at once, it slowed LaCAM's first plan
  // by 22% with a free second core and by 81% with two runs at once).
  double portfolio_delay_ms = 1000;
  // After the first solution, bounded by time, with threads >= 2 and within
  // portfolio_max_work (its own tables): a second refiner on the second core
  // (src/solvers/lacam/second_refiner.hpp), refining the same plan
  // (refine_shared) or, without, exchanging plans every refine_epoch_ms.
  bool parallel_refine = true;
  double refine_epoch_ms = 200;
  // The two refiners share one plan through a log of accepted changes
  // (src/solvers/lacam/change_log.hpp), each seeding its half of the agents,
  // instead of exchanging whole plans at the end of each epoch (0: the
  // exchange, for the ablation). Epochs then only pace the second refiner.
  bool refine_shared = true;
  // With capped tables the refiners build exact ones of their own
  // (TableParams::refine_exact_work): each as a refiner first needs it (c*_i
  // come from the solver setup), instead of all of them before the first
  // iteration (0: that warm-up, for the ablation; on two threads it took
  // 1.3-2.3 s at 400 agents on warehouse-20-40-10-2-2, a third of a 3.3 s run).
  bool refine_lazy_tables = true;
  // And, bounded by time on two threads without a second refiner, a thread
  // builds them, most delayed agent first (src/solvers/lacam/table_builder.hpp).
  bool refine_table_builder = true;
  // And until the builder has an agent's exact table, the refiner's A* uses
  // a capped one (the run's exact radius, cheap) with KinematicBound beyond
  // it, instead of building the exact table itself or waiting for the
  // builder (0: as before). The builder's tables replace those as they come.
  // At 400 agents on warehouse-20-40-10-2-2 the refiner had waited for the
  // builder 0.8 s and built a quarter of the tables itself in its first 3 s.
  bool refine_bound_tables = true;
  // A paired epoch in which the calling thread got less than this share of a
  // core (its CPU time over the epoch's wall time) means that no core was
  // free (another solve on the machine): the second refiner then pauses for
  // refine_pause_epochs epochs, and the calling thread refines alone. At -j 2
  // on empty-32-32 (200 agents, 25 seeds, one run) SoC/LB at 3.3 s was 1.507
  // paced, 1.506 with one refiner, 1.550 with two always (docs/decisions.md).
  // 0: never pause.
  double refine_busy_share = 0.75;
  int refine_pause_epochs = 10;
  // Endgame (src/solvers/lacam/endgame.hpp): every endgame_patience PIBT
  // calls (doubling after each attempt that adds nothing), when the node of
  // least h has at most endgame_max_agents agents away from their goals, each
  // connected part of the region within endgame_radius * 2^(attempt mod 3)
  // cells of their routes with at most endgame_max_neighbourhood agents is
  // solved as an instance of its own: by LaCAM (endgame_pibt_calls at most),
  // else by LNS2 (endgame_iterations at most).
  bool endgame = true;
  int endgame_max_agents = 16;
  // ... or this share of the fleet, whichever is more (the jams of a large
  // fleet leave more agents away: 89 of 4,000; docs/decisions.md, "The
  // endgame at large fleets"). 1/32: 16 up to 512 agents.
  double endgame_max_agents_share = 1.0 / 32;
  long long endgame_patience = 20000;
  int endgame_max_doublings = 20;  // of the wait after failed attempts
  int endgame_radius = 2;
  int endgame_max_neighbourhood = 96;
  // 40 iterations and 20,000 expansions: with LNS2's own 200 and 200,000 one
  // attempt on 17 agents of warehouse-10-20-10-2-1 took 2.7 s and failed.
  int endgame_iterations = 40;
  long long endgame_pibt_calls = 50000;
  // Lns2Params::initial_wide_budget and repair_wide_budget of the endgame's LNS2.
  std::int64_t endgame_wide_budget = 20000;
  // Stop the search (status timeout) after this many PIBT calls; 0: no bound.
  // The endgame's LaCAM uses it (work, not time: deterministic).
  long long max_pibt_calls = 0;
};

struct Lns2Params {
  Lns2Neighborhood neighborhood = Lns2Neighborhood::kAdaptive;
  int neighbor_size = 8;  // N: agents replanned per iteration
  // After the first collision-free plan, keep improving SoC until the deadline.
  bool refine = false;
  // Destroy-repair (and refine) iterations in total; 0: until the deadline.
  // Not a CLI flag: it makes anytime runs reproducible in tests.
  int max_iterations = 0;
  // Soft A* arrival bound (a cap on the search horizon): a replanned path
  // reaches the goal by max(c*_i + horizon_slack, previous length +
  // horizon_growth), so the previous path always fits and the bound can grow
  // where agents need to wait longer; horizon_slack < 0: no bound.
  int horizon_slack = 24;
  int horizon_growth = 8;
  // Slack of the initial soft PP (no previous path yet; smaller, as it plans
  // every agent); < 0: horizon_slack.
  int initial_slack = 16;
  // A soft search first runs without an arrival bound (only the table's static
  // layer bounds it, as in PP) and falls back to the bounds above after this
  // many expansions; <= 0: the bounds from the start. Separate budgets for
  // the initial soft PP and for the repair searches.
  std::int64_t initial_wide_budget = 200000;
  std::int64_t repair_wide_budget = 200000;
  double reaction_factor = 0.01;  // adaptive weights (LNS2): w <- r * gain / N + (1 - r) * w
  double decay_factor = 0.01;     // w <- (1 - decay) * w after an iteration without gain
};

// The distance tables every solver shares (solver_setup.hpp).
// Whether capped tables follow keep-right lanes (TableParams::lanes).
enum class LaneMode : std::uint8_t { kAuto, kOn, kOff };
std::string to_string(LaneMode mode);  // "auto" | "on" | "off"
std::optional<LaneMode> parse_lane_mode(std::string_view name);

struct TableParams {
  // Exact radius R of the goal tables (DistanceTable): 0 = exact tables
  // (1.125 bytes per state of the state graph per agent); R > 0 = exact up to R
  // steps from the goal, an estimate beyond (the scalable heuristic of large
  // fleets); -1 = auto: R = auto_radius once agents x states exceed auto_work.
  // 2^27: about 216 agents on warehouse-20-40-10-2-2 (620,096 states), where
  // exact tables take 1.8 s of a 10 s budget on this VM and 3x that on a
  // slower one; 2,500 agents on random-64-64-20, where the estimate costs
  // plan quality (docs/decisions.md).
  int exact_radius = -1;
  int auto_radius = 16;
  std::size_t auto_work = std::size_t{1} << 27;
  // Share of the time left after the tables that the A* for exact c*_i
  // (capped tables) may take before the search starts; agents not done by
  // then count in soc_lb with a lower bound (soc_lb_exact=0). On a
  // 1000 x 1000 map one A* can take seconds.
  double exact_lb_share = 0.25;
  // The warm-up labels every state within c*_i + this many steps of agent
  // i's goal, on all threads, instead of stopping at its start: the search
  // reads that far anyway (7 steps beyond c*_i, median over agents, at 200
  // agents on random-64-64-20), and there it would extend the tables on one
  // thread (docs/decisions.md, Warm-up margin).
  int warm_up_margin = 8;
  // Exact tables search from the goal towards the agent's start (A*, h = cell
  // distance / Vmax) instead of breadth-first: the same distances, and the
  // states near the agent's way are known after fewer expansions
  // (docs/decisions.md, "Guided tables"). false: breadth-first (ablation).
  bool guided_tables = true;
  // Capped tables' far field follows keep-right lanes in two-lane aisles
  // (LaneGuidance): in PIBT's estimate beyond the exact radius a move against
  // a lane counts 1 + lane_penalty cells and a lane change 1 +
  // lane_change_penalty. Exact distances, c*_i and soc_lb are unchanged.
  // kAuto: on once agents reach lane_auto_density x the passable cells. On
  // warehouse-20-40-10-2-2 (1/16 is 2,422 agents there) lanes solved 2,500
  // and 3,000 agents 3/3 in about 4 and 7 s against 1/3 and 0/3 without, were
  // even at 2,000 and cost SoC and time at 1,000 (docs/decisions.md, "Lane
  // guidance").
  LaneMode lanes = LaneMode::kAuto;
  double lane_auto_density = 1.0 / 16;
  int lane_penalty = 8;
  int lane_change_penalty = 16;
  // Anytime refinement replans agents with space-time A*, which needs exact
  // distances: with capped tables it found 8 improvements in 9,295
  // iterations at 400 agents on warehouse-20-40-10-2-2 (SoC/LB 1.41 -> 1.37).
  // So when the run's tables are capped and agents x states stay within
  // this, the refiner builds exact tables of its own (1.125 bytes per state per
  // agent: 0.6 GB at 865 agents there); beyond, it uses the capped ones.
  std::size_t refine_exact_work = std::size_t{1} << 29;
};

struct SolverParams {
  TableParams tables;
  PpParams pp;
  PibtParams pibt;
  LacamParams lacam;
  Lns2Params lns2;
};

}  // namespace mawpf
