#pragma once
// Lifelong MAWPF (SPEC 8): a fleet that keeps working. Tasks (cells) are
// handed out in file order by the fixed assignment rule; the planner is the
// rolling-horizon multi-step PIBT: each step it plans L steps from the current
// configuration and commits the first, then hands out the tasks that were
// finished.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "mawpf/model/instance.hpp"
#include "mawpf/solvers/solver_params.hpp"

namespace mawpf::lifelong {

inline constexpr int kAutoRadius = 64;
// agents x states of the state graph above which auto caps the tables: the
// table work of a step grows with both (tasks finish at a rate ~ agents).
inline constexpr std::size_t kAutoRadiusWork = std::size_t{1} << 29;

// The planner of a step: rolling-horizon PIBT (one generator call per step)
// or windowed LaCAM (a depth-limited LaCAM search; windowed_lacam.hpp).
enum class LifelongPlanner : std::uint8_t { kPibt, kLacam };

struct LifelongParams {
  LifelongPlanner planner = LifelongPlanner::kPibt;
  int window = 4;               // windowed LaCAM: W, steps the search plans ahead
  long long window_nodes = 32;  // windowed LaCAM: generator calls per search (its budget)
  int commit = 1;               // windowed LaCAM: steps of each search's path committed (1..W)
  int steps = 1000;             // T
  double step_time_ms = 1000;   // planning budget of one step (wall clock)
  int prefetch = 64;            // upcoming tasks whose tables a worker thread builds ahead (0: no worker)
  int table_cache_mb = 512;     // idle goal tables kept (LRU); tables in use are extra
  // Goal tables exact up to this distance, estimated beyond (0: exact
  // everywhere); -1: kAutoRadius when agents x states exceeds kAutoRadiusWork,
  // else exact (docs/decisions.md).
  int exact_radius = -1;
  int stuck_window = 100;       // W: steps without a new best distance that make an agent stuck
  bool unstick = true;          // priority boost for stuck agents (docs/decisions.md)
  // Nested PIBT calls (priority inheritance) allowed in one step, all
  // top-level calls together (0: only PIBT's per-subtree budget);
  // docs/decisions.md ("Step call budget").
  long long step_calls = 100000;
  int max_fallback = 1;         // steps in a row taken from the last plan when a step runs out of budget
  // PIBT's parameters; best-first candidates are off here: with them the
  // throughput fell on random-64-64-20 at 300 agents (2.60 / 1.70 tasks per
  // step against 2.75 / 2.59, seeds 1-2, 500 steps) and stayed the same on
  // the warehouse (docs/decisions.md, "Best-first candidates").
  PibtParams pibt = [] {
    PibtParams p;
    p.best_first = false;
    return p;
  }();
};

// One committed step, for progress displays.
struct StepInfo {
  int t = 0;                  // Q_t was just committed
  double step_ms = 0;         // planning time of this step (wall clock)
  double step_cpu_ms = 0;     // ... CPU time of the planning thread
  long long tasks_finished = 0;
  double mean_step_ms = 0;
  double max_step_ms = 0;
};

struct LifelongResult {
  std::vector<Config> plan;  // Q_0 .. Q_T (fewer when not completed)
  bool completed = false;    // all T steps planned
  long long tasks_finished = 0;
  std::vector<int> finished_per_agent;
  std::vector<double> step_ms;      // wall clock per step
  std::vector<double> step_cpu_ms;  // CPU time of the planning thread per step
  long long stuck_events = 0;     // agents that reached W steps without progress
  long long fallback_steps = 0;   // steps taken from the previous plan (generator failed or ran out of time)
  long long stop_steps = 0;       // ... no fallback left: every agent braked (checked collision-free)
  long long overrun_steps = 0;    // ... braking not free either: re-planned without a budget
  long long window_searches = 0;  // windowed LaCAM searches run
  long long window_goals = 0;     // ... that met the goal test (W steps, h below the start's)
  long long window_calls = 0;     // ... generator calls in them
  long long pibt_calls = 0;       // PIBT(i) calls (top-level and inherited) of the whole run
  long long unreachable_tasks = 0;  // tasks outside the agent's component (agent parks)
  long long tables_requested = 0, tables_ready = 0, tables_built_ahead = 0, tables_evicted = 0, tables_reused = 0,
            tables_waited = 0;
  std::size_t tables_peak_bytes = 0;
  int exact_radius = 0;  // the radius used (LifelongParams::exact_radius resolved)
};

// Runs T steps from instance.starts (instance.goals are ignored). `tasks` are
// task cells in file order. Same seed, same plan when the step budget never
// binds (a budget that cuts a step short makes the plan timing-dependent).
LifelongResult run(const Instance& instance, const std::vector<int>& tasks, const LifelongParams& params,
                   std::uint64_t seed, const std::function<void(const StepInfo&)>& on_step = {});

}  // namespace mawpf::lifelong
