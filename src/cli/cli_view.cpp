// `mawpf view` (one self-contained HTML page) and `mawpf export` (JSON or
// Kei18/mapf-visualizer lines). Formats: docs/viewer.md.
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/cli_common.hpp"
#include "cli/cli_internal.hpp"
#include "cli/cli_numbers.hpp"
#include "mawpf/util/error.hpp"
#include "mawpf/model/instance.hpp"
#include "mawpf/io/plan_export.hpp"
#include "mawpf/io/result_io.hpp"
#include "mawpf/io/tasks.hpp"
#include "mawpf/validate/lifelong_validator.hpp"
#include "mawpf/io/timed_trajectory.hpp"
#include "mawpf/validate/validator.hpp"

namespace mawpf::cli {

namespace {

struct ViewFlags {
  std::string map, result, output = "plan.html", title, tasks;
  FileFlags files;
};

// A lifelong result: the steps checked; with --tasks also the finishes,
// and each agent's task over time for the page.
ValidationReport check_lifelong(const ViewFlags& f, const Instance& instance, const ResultFile& result,
                                LifelongView& view) {
  if (f.tasks.empty()) return validate_steps(instance, result.plan);
  const TaskList tasks = load_tasks_file(f.tasks, *instance.grid, f.files);
  const LifelongReport report = validate_lifelong_result(instance, result, tasks.cells);
  view = lifelong_view(instance.num_agents(), tasks.cells, report);
  ValidationReport out;
  out.violation = report.violation;
  return out;
}

int run_view(const ViewFlags& f, Streams io) {
  refuse_output_over_input(f.output, {f.map, f.result});
  auto grid = load_shared_map(f.map, f.files);
  const ResultFile result = load_result_file(f.result, *grid, f.files);
  if (!f.tasks.empty() && !result.lifelong) throw UsageError("--tasks applies to lifelong results only");
  // The page opens for any readable result; the validator's first violation
  // (judged against the result's own starts and goals) is shown on it.
  const Instance instance =
      make_instance(grid, result.params, result.starts, result.lifelong ? result.starts : result.goals);
  LifelongView lifelong;
  const ValidationReport report =
      result.lifelong ? check_lifelong(f, instance, result, lifelong) : validate_result(instance, result);
  const LifelongView* shown = result.lifelong && !f.tasks.empty() ? &lifelong : nullptr;
  const std::string title = f.title.empty()
                                ? std::filesystem::path(f.result).filename().string() + " on " +
                                      std::filesystem::path(result.map_file).filename().string()
                                : f.title;
  write_text_file(f.output, render_viewer_html(result, *grid, report.violation, title, shown),
                  {f.map, f.result});
  io.out << "wrote " << f.output << ": " << result.agents << " agents, "
         << (result.plan.empty() ? std::string("no plan")
                                 : std::to_string(result.plan.size()) + " configurations")
         << ", "
         << (report.valid() ? std::string("valid") : "invalid: " + report.violation->message)
         << "\n";
  return 0;
}

struct ExportFlags {
  std::string map, result, output, format;
  bool no_orientation = false;
  TimedFrame frame;  // --cell-size, --step-time (timed formats only)
  CLI::Option* cell_size = nullptr;
  CLI::Option* step_time = nullptr;
  FileFlags files;
};

std::string export_text(const ExportFlags& f, const ResultFile& result, const Grid& grid) {
  if (f.format == "json") return export_plan_json(result, grid);
  if (f.format == "timed-json") return export_timed_json(result, grid, f.frame, f.result);
  if (f.format == "timed-csv") return export_timed_csv(result, grid, f.frame, f.result);
  return export_mapf_visualizer(result, grid, f.result, !f.no_orientation);
}

int run_export(const ExportFlags& f, Streams io) {
  if (f.no_orientation && f.format != "mapf-visualizer") {
    throw UsageError("--no-orientation applies to --format mapf-visualizer only");
  }
  const bool timed = f.format.rfind("timed-", 0) == 0;
  if (!timed && (f.cell_size->count() > 0 || f.step_time->count() > 0)) {
    throw UsageError("--cell-size and --step-time apply to --format timed-json and timed-csv only");
  }
  const bool to_stdout = f.output.empty() || f.output == "-";
  if (!to_stdout) refuse_output_over_input(f.output, {f.map, f.result});
  auto grid = load_shared_map(f.map, f.files);
  const ResultFile result = load_result_file(f.result, *grid, f.files);
  const std::string text = export_text(f, result, *grid);
  if (to_stdout) {
    io.out << text;
  } else {
    write_text_file(f.output, text, {f.map, f.result});
  }
  return 0;
}

}  // namespace

Action add_view(CLI::App& app) {
  auto flags = std::make_shared<ViewFlags>();
  app.add_option("-m,--map", flags->map, "MovingAI map file")->required();
  app.add_option("result", flags->result, "result file")->required();
  app.add_option("-o,--output", flags->output, "HTML page to write")->capture_default_str();
  app.add_option("--title", flags->title, "page title (default: result file and map names)");
  app.add_option("--tasks", flags->tasks, "task file of a lifelong result: show each agent's task");
  add_file_flags(app, flags->files);
  return [flags](Streams io) { return run_view(*flags, io); };
}

Action add_export(CLI::App& app) {
  auto flags = std::make_shared<ExportFlags>();
  app.add_option("--format", flags->format, "json, mapf-visualizer, timed-json or timed-csv")
      ->required()
      ->check(CLI::IsMember({"json", "mapf-visualizer", "timed-json", "timed-csv"}));
  app.add_option("-m,--map", flags->map, "MovingAI map file")->required();
  app.add_option("result", flags->result, "result file")->required();
  app.add_option("-o,--output", flags->output, "file to write (default: standard output)");
  app.add_flag("--no-orientation", flags->no_orientation,
               "mapf-visualizer: positions only, no headings");
  flags->cell_size = app.add_option("--cell-size", flags->frame.cell_size, "timed-*: metres per cell")
                         ->capture_default_str()
                         ->transform(strict_positive("metres"));
  flags->step_time = app.add_option("--step-time", flags->frame.step_time, "timed-*: seconds per step")
                         ->capture_default_str()
                         ->transform(strict_positive("seconds"));
  add_file_flags(app, flags->files);
  return [flags](Streams io) { return run_export(*flags, io); };
}

}  // namespace mawpf::cli
