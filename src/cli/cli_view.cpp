// `mawpf view` (one self-contained HTML page) and `mawpf export` (JSON or
// Kei18/mapf-visualizer lines). Formats: docs/viewer.md.
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/cli_common.hpp"
#include "cli/cli_internal.hpp"
#include "mawpf/util/error.hpp"
#include "mawpf/model/instance.hpp"
#include "mawpf/io/plan_export.hpp"
#include "mawpf/io/result_io.hpp"
#include "mawpf/validate/validator.hpp"

namespace mawpf::cli {

namespace {

struct ViewFlags {
  std::string map, result, output = "plan.html", title;
  FileFlags files;
};

int run_view(const ViewFlags& f, Streams io) {
  refuse_output_over_input(f.output, {f.map, f.result});
  auto grid = load_shared_map(f.map, f.files);
  const ResultFile result = load_result_file(f.result, *grid, f.files);
  // The page opens for any readable result; the validator's first violation
  // (judged against the result's own starts and goals) is shown on it.
  const Instance instance = make_instance(grid, result.params, result.starts, result.goals);
  const ValidationReport report = validate_result(instance, result);
  const std::string title = f.title.empty()
                                ? std::filesystem::path(f.result).filename().string() + " on " +
                                      std::filesystem::path(result.map_file).filename().string()
                                : f.title;
  write_text_file(f.output, render_viewer_html(result, *grid, report.violation, title), {f.map, f.result});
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
  FileFlags files;
};

int run_export(const ExportFlags& f, Streams io) {
  if (f.no_orientation && f.format != "mapf-visualizer") {
    throw UsageError("--no-orientation applies to --format mapf-visualizer only");
  }
  const bool to_stdout = f.output.empty() || f.output == "-";
  if (!to_stdout) refuse_output_over_input(f.output, {f.map, f.result});
  auto grid = load_shared_map(f.map, f.files);
  const ResultFile result = load_result_file(f.result, *grid, f.files);
  const std::string text = f.format == "json"
                               ? export_plan_json(result, *grid)
                               : export_mapf_visualizer(result, *grid, f.result, !f.no_orientation);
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
  add_file_flags(app, flags->files);
  return [flags](Streams io) { return run_view(*flags, io); };
}

Action add_export(CLI::App& app) {
  auto flags = std::make_shared<ExportFlags>();
  app.add_option("--format", flags->format, "json or mapf-visualizer")
      ->required()
      ->check(CLI::IsMember({"json", "mapf-visualizer"}));
  app.add_option("-m,--map", flags->map, "MovingAI map file")->required();
  app.add_option("result", flags->result, "result file")->required();
  app.add_option("-o,--output", flags->output, "file to write (default: standard output)");
  app.add_flag("--no-orientation", flags->no_orientation,
               "mapf-visualizer: positions only, no headings");
  add_file_flags(app, flags->files);
  return [flags](Streams io) { return run_export(*flags, io); };
}

}  // namespace mawpf::cli
