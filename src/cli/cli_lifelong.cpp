// `mawpf lifelong` and `mawpf gen-tasks` (SPEC 8).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/cli_common.hpp"
#include "cli/cli_internal.hpp"
#include "cli/cli_lifelong.hpp"
#include "cli/cli_numbers.hpp"
#include "mawpf/io/file_safety.hpp"
#include "mawpf/io/result_io.hpp"
#include "mawpf/io/scenario.hpp"
#include "mawpf/io/tasks.hpp"
#include "mawpf/solvers/lifelong.hpp"
#include "mawpf/util/deadline.hpp"
#include "mawpf/validate/lifelong_validator.hpp"

namespace mawpf::cli {

namespace {

struct GenTasksFlags {
  std::string map, output;
  int count = 0;
  std::uint64_t seed = 0;
  FileFlags files;
};

// Upper bounds of --count and --steps: a task file of 2^26 lines is about
// 700 MB; a run of 2^24 steps at one agent is a 100 MB result.
constexpr int kMaxTasks = 1 << 26;
constexpr int kMaxSteps = 1 << 24;

int run_gen_tasks(const GenTasksFlags& f, Streams io) {
  if (f.count < 1) throw UsageError("--count must be at least 1");
  refuse_output_over_input(f.output, {f.map});
  auto grid = load_shared_map(f.map, f.files);
  write_text_file(f.output, format_tasks(*grid, generate_tasks(*grid, f.count, f.seed)), {f.map});
  io.out << "wrote " << f.count << " tasks to " << f.output << "\n";
  return 0;
}

// The one-line progress display: on a terminal it is redrawn in place (at
// most 4 times a second, from 2 s on); with -v 1 and no terminal one line
// every 10 s. Runs shorter than 2 s print nothing.
class Progress {
 public:
  Progress(std::ostream& err, int verbosity, int steps)
      : err_(err), tty_(isatty(STDERR_FILENO) == 1), on_(tty_ || verbosity >= 1), verbosity_(verbosity), steps_(steps) {}
  void update(const lifelong::StepInfo& s) {
    if (verbosity_ >= 2) {  // one line per step, for profiling
      err_ << "step " << s.t << " wall_ms " << s.step_ms << " cpu_ms " << s.step_cpu_ms << " finished "
           << s.tasks_finished << "\n";
      return;
    }
    if (!on_) return;
    const double now = clock_.elapsed_ms();
    if (now < 2000 || now - last_ < (tty_ ? 250 : 10000)) return;
    last_ = now;
    err_ << (tty_ ? "\r" : "") << line(s) << (tty_ ? "" : "\n") << std::flush;
    drawn_ = tty_;
  }
  void finish() {
    if (drawn_) err_ << "\n" << std::flush;
  }

 private:
  std::string line(const lifelong::StepInfo& s) const {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, "step %d/%d  finished %lld  throughput %.3f  step ms mean %.1f max %.1f",
                  s.t, steps_, s.tasks_finished, static_cast<double>(s.tasks_finished) / s.t, s.mean_step_ms,
                  s.max_step_ms);
    return buffer;
  }
  std::ostream& err_;
  bool tty_, on_, drawn_ = false;
  int verbosity_, steps_;
  Deadline clock_;
  double last_ = -1e9;
};

std::string format_number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", x);
  return buffer;
}

using Keys = std::vector<std::pair<std::string, std::string>>;

Keys lifelong_keys(const LifelongFlags& f, const lifelong::LifelongResult& r) {
  long long never = 0;
  for (int k : r.finished_per_agent) never += k == 0 ? 1 : 0;
  double sum = 0, max = 0;
  for (double ms : r.step_ms) {
    sum += ms;
    max = std::max(max, ms);
  }
  double cpu_sum = 0, cpu_max = 0;
  for (double ms : r.step_cpu_ms) {
    cpu_sum += ms;
    cpu_max = std::max(cpu_max, ms);
  }
  const int steps = static_cast<int>(r.plan.size()) - 1;
  auto n = [](long long v) { return std::to_string(v); };
  return {{"steps", n(steps)},
          {"tasks_finished", n(r.tasks_finished)},
          {"throughput", format_number(steps > 0 ? static_cast<double>(r.tasks_finished) / steps : 0)},
          {"agents_never_finished", n(never)},
          {"mean_step_ms", format_number(r.step_ms.empty() ? 0 : sum / r.step_ms.size())},
          {"max_step_ms", format_number(max)},
          {"mean_step_cpu_ms", format_number(r.step_cpu_ms.empty() ? 0 : cpu_sum / r.step_cpu_ms.size())},
          {"max_step_cpu_ms", format_number(cpu_max)},
          {"step_time", format_number(f.params.step_time_ms)},
          {"horizon", n(f.params.pibt.horizon)},
          {"subtree_budget", n(f.params.pibt.subtree_budget)},
          {"push_limit", n(push_limit_for(f.params.pibt, false).push_limit)},
          {"step_calls", n(f.params.step_calls)},
          {"planner", f.planner},
          {"window", n(f.params.window)},
          {"window_nodes", n(f.params.window_nodes)},
          {"commit", n(f.params.commit)},
          {"window_searches", n(r.window_searches)},
          {"window_goals", n(r.window_goals)},
          {"window_calls", n(r.window_calls)},
          {"pibt_calls", n(r.pibt_calls)},
          {"exact_radius", n(r.exact_radius)},
          {"stuck_window", n(f.params.stuck_window)},
          {"stuck_events", n(r.stuck_events)},
          {"unstick", n(f.no_unstick ? 0 : 1)},
          {"fallback_steps", n(r.fallback_steps)},
          {"stop_steps", n(r.stop_steps)},
          {"overrun_steps", n(r.overrun_steps)},
          {"unreachable_tasks", n(r.unreachable_tasks)},
          {"tables_requested", n(r.tables_requested)},
          {"tables_ready", n(r.tables_ready)},
          {"tables_built_ahead", n(r.tables_built_ahead)},
          {"tables_evicted", n(r.tables_evicted)},
          {"tables_reused", n(r.tables_reused)},
          {"tables_waited", n(r.tables_waited)},
          {"tables_peak_mb", n(static_cast<long long>(r.tables_peak_bytes >> 20))},
          {"seed", n(static_cast<long long>(f.seed))},
          {"scen_file", f.scen},
          {"tasks_file", f.tasks}};
}


int run_lifelong(const LifelongFlags& f, Streams io) {
  check_lifelong_flags(f);
  refuse_output_over_input(f.output, {f.map, f.scen, f.tasks});  // before any work
  auto grid = load_shared_map(f.map, f.files);
  Instance instance =
      build_instance(grid, load_scenario_file(f.scen, f.files), f.agents, f.model.to_params(), f.seed);
  instance.map_file = f.map;
  const TaskList tasks = load_tasks_file(f.tasks, *grid, f.files);
  Progress progress(io.err, f.verbosity, f.params.steps);
  LifelongRun run = run_lifelong_on(
      instance, tasks, f, [&](const lifelong::StepInfo& s) { progress.update(s); }, io.err);
  progress.finish();
  write_text_file(f.output, format_result(run.file, *grid, run.extra), {f.map, f.scen, f.tasks});
  if (f.verbosity >= 1) {
    const auto& keys = run.extra;
    io.out << "lifelong: steps=" << keys[0].second << " tasks_finished=" << run.result.tasks_finished
           << " throughput=" << keys[2].second << " mean_step_ms=" << keys[4].second
           << " max_step_ms=" << keys[5].second << " stuck_events=" << run.result.stuck_events << " -> "
           << f.output << "\n";
  }
  return run.file.solved ? 0 : 1;
}

}  // namespace

void check_lifelong_flags(const LifelongFlags& f) {
  if (f.agents < 1) throw UsageError("-N must be at least 1");
  if (f.params.steps < 1) throw UsageError("--steps must be at least 1");
  if (!(f.params.step_time_ms > 0)) throw UsageError("--step-time must be positive");
  if (f.params.stuck_window < 1) throw UsageError("--stuck-window must be at least 1");
  if (f.planner != "pibt" && f.planner != "lacam") throw UsageError("--planner must be pibt or lacam");
  if (f.params.commit < 1 || f.params.commit > f.params.window) {
    throw UsageError("--commit must be between 1 and --window");
  }
}

LifelongRun run_lifelong_on(const Instance& instance, const TaskList& tasks, const LifelongFlags& f,
                            const std::function<void(const lifelong::StepInfo&)>& on_step, std::ostream& err) {
  const Deadline clock;
  LifelongRun run;
  run.result = lifelong::run(instance, tasks.cells, f.planner_params(), f.seed, on_step);
  lifelong::LifelongResult& r = run.result;
  const double comp_time_ms = clock.elapsed_ms();
  if (!r.completed) {
    err << "error: stopped after " << r.plan.size() - 1 << " of " << f.params.steps
        << " steps: no collision-free next step was found\n";
  }
  // Safety net: the oracle replays the plan; an invalid one is never written as solved.
  const LifelongReport check = validate_lifelong_plan(instance, r.plan, tasks.cells);
  ResultFile& file = run.file;
  file.lifelong = true;
  file.agents = instance.num_agents();
  file.map_file = instance.map_file;
  file.solver = "pibt";
  file.solved = r.completed && check.valid() && check.tasks_finished == r.tasks_finished;
  file.comp_time_ms = comp_time_ms;
  file.params = instance.params();
  file.starts = instance.starts;
  run.extra = lifelong_keys(f, r);
  if (!check.valid()) {
    err << "error: the lifelong plan is invalid: " << check.violation->message << "\n";
    run.extra.push_back({"self_check", check.violation->message});
    run.self_check = check.violation->message;
  }
  if (file.solved) file.plan = std::move(r.plan);
  r.plan.clear();
  return run;
}

Action add_gen_tasks(CLI::App& app) {
  auto flags = std::make_shared<GenTasksFlags>();
  app.add_option("-m,--map", flags->map, "MovingAI map file")->required();
  app.add_option("--count", flags->count, "number of tasks")->required()->transform(strict_int(1, kMaxTasks));
  app.add_option("--seed", flags->seed, "random seed (same seed, same file)")
      ->capture_default_str()
      ->transform(strict_seed());
  app.add_option("-o,--output", flags->output, "task file to write")->required();
  add_file_flags(app, flags->files);
  return [flags](Streams io) { return run_gen_tasks(*flags, io); };
}

void add_lifelong_setup_flags(CLI::App& app, LifelongFlags& f) {
  lifelong::LifelongParams& p = f.params;
  app.add_option("--steps", p.steps, "steps T of the run")->required()->transform(strict_int(1, kMaxSteps));
  add_instance_flags(app, f.seed, f.model);
  app.add_option("--step-time", p.step_time_ms, "planning budget per step in milliseconds")
      ->capture_default_str()
      ->transform(strict_positive("milliseconds"));
  app.add_option("--planner", f.planner,
                 "planner of a step: pibt (one PIBT call per step) | lacam (windowed LaCAM search, --window)")
      ->capture_default_str()
      ->check(CLI::IsMember({"pibt", "lacam"}));
  app.add_option("--window", p.window, "windowed LaCAM: steps W each search plans ahead")
      ->capture_default_str()
      ->transform(strict_int(1, 64));
  app.add_option("--window-nodes", p.window_nodes, "windowed LaCAM: generator calls per search (its budget)")
      ->capture_default_str()
      ->transform(strict_int(1, 1 << 20));
  app.add_option("--commit", p.commit, "windowed LaCAM: steps of each search's path committed (1..W)")
      ->capture_default_str()
      ->transform(strict_int(1, 64));
  app.add_option("--horizon", p.pibt.horizon, "horizon L of PIBT for MAWPF")
      ->capture_default_str()
      ->transform(strict_int(1, 32));
  app.add_option("--best-first", p.pibt.best_first,
                 "with exact goal tables, PIBT takes each call's free candidates group by group from a "
                 "best-first search (1) or ranks the full cached set (0)")
      ->capture_default_str()
      ->transform(strict_switch());
  app.add_option("--prefetch", p.prefetch, "upcoming tasks whose tables a second thread builds ahead (0: off)")
      ->capture_default_str()
      ->transform(strict_int(0, 1 << 20));
  app.add_option("--table-cache-mb", p.table_cache_mb, "memory for idle goal tables (LRU)")
      ->capture_default_str()
      ->transform(strict_int(0, 1 << 20));
  app.add_option("--exact-radius", p.exact_radius,
                 "goal tables exact up to this distance, estimated from cell distances beyond (0: exact; "
                 "-1: 64 when agents x states > 2^29, else exact)")
      ->capture_default_str()
      ->transform(strict_int(-1, 0xFFFE));
  app.add_option("--max-fallback", p.max_fallback, "steps in a row taken from the last plan when over budget")
      ->capture_default_str()
      ->transform(strict_int(0, 31));
  app.add_option("--subtree-budget", p.pibt.subtree_budget,
                 "nested PIBT calls allowed below one top-level call of a step (priority inheritance)")
      ->capture_default_str()
      ->transform(strict_int(1, 1 << 30));
  app.add_option("--push-limit", p.pibt.push_limit,
                 "a nested PIBT call rejects a candidate that pushes more than this (agents to move, counted per "
                 "step and cell; 0 or -1: no limit)")
      ->capture_default_str()
      ->transform(strict_int(-1, 1 << 20));
  app.add_option("--step-calls", p.step_calls,
                 "nested PIBT calls (priority inheritance) allowed in one step, all agents together (0: no limit)")
      ->capture_default_str()
      ->transform(strict_int(0, 1 << 30));
  app.add_option("--stuck-window", p.stuck_window, "steps without progress that make an agent stuck")
      ->capture_default_str()
      ->transform(strict_int(1, 1 << 30));
  app.add_flag("--no-unstick", f.no_unstick, "count stuck agents but do not boost them");
  app.add_option("-v,--verbose", f.verbosity, "verbosity level (0: silent; 1: summary and progress; 2: one line per step)")
      ->capture_default_str()
      ->transform(strict_int(0, 9));
  add_file_flags(app, f.files);
}

Action add_lifelong(CLI::App& app) {
  auto flags = std::make_shared<LifelongFlags>();
  LifelongFlags& f = *flags;
  app.add_option("-m,--map", f.map, "MovingAI map file")->required();
  app.add_option("-i,--scen", f.scen, "scenario file: the starts (its goals are not used)")->required();
  app.add_option("-N,--agents", f.agents, "number of agents (the first N lines)")
      ->required()
      ->transform(strict_int(1, kMaxAgents));
  app.add_option("--tasks", f.tasks, "task file (SPEC 8)")->required();
  app.add_option("-o,--output", f.output, "result file")->capture_default_str();
  add_lifelong_setup_flags(app, f);
  return [flags](Streams io) { return run_lifelong(*flags, io); };
}

}  // namespace mawpf::cli
