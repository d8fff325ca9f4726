// `mawpf gen` and `mawpf validate`.
#include <iostream>
#include <memory>

#include "cli/cli_common.hpp"
#include "cli/cli_internal.hpp"
#include "cli/cli_numbers.hpp"
#include "mawpf/search/distance_table.hpp"
#include "mawpf/util/error.hpp"
#include "mawpf/io/result_io.hpp"
#include "mawpf/io/scenario.hpp"
#include "mawpf/io/tasks.hpp"
#include "mawpf/io/text.hpp"
#include "mawpf/validate/lifelong_validator.hpp"
#include "mawpf/validate/validator.hpp"

namespace mawpf::cli {

namespace {

struct GenFlags {
  std::string map, output;
  int agents = 0;
  std::uint64_t seed = 0;
  ModelFlags model;
  FileFlags files;
};

int run_gen(const GenFlags& f, Streams io) {
  if (f.agents < 1) throw UsageError("-N must be at least 1");
  const ModelParams params = f.model.to_params();
  refuse_output_over_input(f.output, {f.map});
  auto grid = load_shared_map(f.map, f.files);
  Instance instance = generate_instance(grid, f.agents, params, f.seed);
  // optimal_length holds c*_i in the MAWPF state graph for the given model.
  write_text_file(f.output, format_scenario(instance, start_distances_low_memory(instance, 2)), {f.map});
  io.out << "wrote " << f.agents << " agents to " << f.output << "\n";
  return 0;
}

struct ValidateFlags {
  std::string map, result, scen, tasks;
  bool check_lb = false;
  FileFlags files;
};

// The reference instance: the scenario's when -i is given (headings of plain
// lines from the result's seed), else the result's own starts and goals.
Instance reference_instance(const ValidateFlags& f, std::shared_ptr<const Grid> grid, const ResultFile& r) {
  if (f.scen.empty()) return make_instance(std::move(grid), r.params, r.starts, r.lifelong ? r.starts : r.goals);
  std::uint64_t seed = 0;
  if (const auto it = r.keys.find("seed"); it != r.keys.end()) {
    const auto parsed = parse_uint64(it->second);
    if (!parsed) {
      throw InputError(f.result, r.key_lines.at("seed"),
                       "'seed' must be a decimal integer in [0, 2^64-1], got " + quote(it->second));
    }
    seed = *parsed;
  }
  return build_instance(std::move(grid), load_scenario_file(f.scen, f.files), r.agents, r.params, seed);
}

// A lifelong result (SPEC 8): steps checked, finishes recomputed from the tasks.
int run_validate_lifelong(const ValidateFlags& f, const ResultFile& result, const Instance& instance, Streams io) {
  if (f.tasks.empty()) throw UsageError(f.result + ": a lifelong result (lifelong=1) needs --tasks to be validated");
  const TaskList tasks = load_tasks_file(f.tasks, *instance.grid, f.files);
  const LifelongReport report = validate_lifelong_result(instance, result, tasks.cells);
  if (!report.valid()) {
    io.out << "invalid: " << report.violation->message << "\n";
    return 1;
  }
  io.out << "valid: agents=" << result.agents << " solved=" << (result.solved ? 1 : 0)
         << " lifelong=1 steps=" << report.steps_count << " tasks_finished=" << report.tasks_finished << "\n";
  return 0;
}

int run_validate(const ValidateFlags& f, Streams io) {
  auto grid = load_shared_map(f.map, f.files);
  const ResultFile result = load_result_file(f.result, *grid, f.files);
  const Instance instance = reference_instance(f, grid, result);
  if (result.lifelong || !f.tasks.empty()) return run_validate_lifelong(f, result, instance, io);
  ValidationReport report = validate_result(instance, result);
  if (report.valid() && result.solved && (result.starts != instance.starts || result.goals != instance.goals)) {
    Violation v;
    v.rule = result.starts != instance.starts ? "wrong-start" : "wrong-goal";
    v.message = "the result's " + std::string(v.rule == "wrong-start" ? "starts" : "goals") +
                " differ from the scenario's";
    report.violation = v;
  }
  if (report.valid() && f.check_lb) report.violation = check_lower_bound(instance, result, 2);
  if (!report.valid()) {
    io.out << "invalid: " << report.violation->message << "\n";
    return 1;
  }
  io.out << "valid: agents=" << result.agents << " solved=" << (result.solved ? 1 : 0) << " soc=" << report.soc
         << " makespan=" << report.makespan << "\n";
  return 0;
}

}  // namespace

Action add_gen(CLI::App& app) {
  auto flags = std::make_shared<GenFlags>();
  app.add_option("-m,--map", flags->map, "MovingAI map file")->required();
  app.add_option("-N,--agents", flags->agents, "number of agents")
      ->required()
      ->transform(strict_int(1, kMaxAgents));
  app.add_option("--seed", flags->seed, "random seed (same seed, same file)")
      ->capture_default_str()
      ->transform(strict_seed());
  app.add_option("-o,--output", flags->output, "scenario file to write")->required();
  app.add_option("--vmax", flags->model.vmax, "model used for optimal_length (c*_i)")
      ->capture_default_str()
      ->transform(strict_int(1, ModelParams::kMaxVmax));
  app.add_option("--trot", flags->model.trot, "model used for optimal_length (c*_i)")
      ->capture_default_str()
      ->transform(strict_int(1, ModelParams::kMaxTrot));
  add_file_flags(app, flags->files);
  return [flags](Streams io) { return run_gen(*flags, io); };
}

Action add_validate(CLI::App& app) {
  auto flags = std::make_shared<ValidateFlags>();
  app.add_option("-m,--map", flags->map, "MovingAI map file")->required();
  app.add_option("result", flags->result, "result file")->required();
  app.add_option("-i,--scen", flags->scen, "scenario to check starts and goals against");
  app.add_option("--tasks", flags->tasks, "task file of a lifelong result (SPEC 8): finishes are recomputed");
  app.add_flag("--check-lb", flags->check_lb,
               "recompute soc_lb (sum of c*_i, one distance table per agent) and reject a wrong one");
  add_file_flags(app, flags->files);
  return [flags](Streams io) { return run_validate(*flags, io); };
}

}  // namespace mawpf::cli
