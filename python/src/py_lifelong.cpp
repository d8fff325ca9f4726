// mawpf.lifelong and mawpf.LifelongResult: `mawpf lifelong`'s parser and
// pipeline (src/cli/cli_lifelong.hpp) on starts and tasks from files or arrays,
// and mawpf.generate_tasks (`mawpf gen-tasks`).
#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "cli/cli_internal.hpp"
#include "cli/cli_lifelong.hpp"
#include "mawpf/io/plan_export.hpp"
#include "mawpf/util/error.hpp"
#include "mawpf/validate/lifelong_validator.hpp"

namespace mawpf::python {

namespace {

struct LifelongOutcome {
  cli::LifelongRun run;
  Instance instance;
  TaskList tasks;
};

cli::LifelongFlags parse_lifelong_flags(const std::vector<std::string>& args, int agents) {
  cli::LifelongFlags f;
  CLI::App app{"mawpf lifelong"};
  cli::add_lifelong_setup_flags(app, f);
  std::vector<const char*> argv = {"lifelong"};
  for (const auto& a : args) argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());  // CLI::ParseError -> ValueError
  f.agents = agents;
  cli::check_lifelong_flags(f);
  return f;
}

// Rows (x, y) -> task cells, checked as a task file's lines are (row k = task k+1).
TaskList tasks_from_array(const py::array_t<double>& rows, const Grid& grid) {
  constexpr const char* kSource = "tasks";
  if (rows.ndim() != 2 || rows.shape(1) != 2) throw InputError(kSource, 0, "expected an array of shape (tasks, 2): x, y");
  TaskList tasks;
  tasks.file = kSource;
  const auto view = rows.unchecked<2>();
  for (py::ssize_t k = 0; k < rows.shape(0); ++k) {
    const int row = static_cast<int>(k) + 1;
    const double x = view(k, 0), y = view(k, 1);
    if (x != std::floor(x) || y != std::floor(y) || std::abs(x) > 1e9 || std::abs(y) > 1e9) {
      throw InputError(kSource, row, "x and y must be whole numbers");
    }
    const std::string where = "task (" + std::to_string(static_cast<long long>(x)) + "," +
                              std::to_string(static_cast<long long>(y)) + ")";
    if (!grid.inside(static_cast<int>(x), static_cast<int>(y))) throw InputError(kSource, row, where + " is outside the map");
    if (!grid.passable(static_cast<int>(x), static_cast<int>(y))) throw InputError(kSource, row, where + " is on a blocked cell");
    tasks.cells.push_back(grid.cell(static_cast<int>(x), static_cast<int>(y)));
    tasks.lines.push_back(row);
  }
  return tasks;
}

LifelongOutcome lifelong_files(const std::string& map, const std::string& scen, int agents, const std::string& tasks,
                               const std::vector<std::string>& args) {
  cli::LifelongFlags f = parse_lifelong_flags(args, agents);
  py::gil_scoped_release release;
  auto grid = cli::load_shared_map(map, f.files);
  LifelongOutcome out{{}, build_instance(grid, cli::load_scenario_file(scen, f.files), f.agents, f.model.to_params(), f.seed),
                      cli::load_tasks_file(tasks, *grid, f.files)};
  out.instance.map_file = map;
  out.run = cli::run_lifelong_on(out.instance, out.tasks, f, {}, std::cerr);
  return out;
}

LifelongOutcome lifelong_memory(std::shared_ptr<Grid> grid, const py::array_t<double>& starts,
                                const py::array_t<double>& task_rows, const std::vector<std::string>& args) {
  // The goals of a lifelong instance are not used: the starts stand in for them.
  const Scenario scenario = scenario_from_arrays(starts, starts, *grid);
  cli::LifelongFlags f = parse_lifelong_flags(args, static_cast<int>(scenario.entries.size()));
  LifelongOutcome out{{}, {}, tasks_from_array(task_rows, *grid)};
  py::gil_scoped_release release;
  out.instance = build_instance(grid, scenario, f.agents, f.model.to_params(), f.seed);
  out.instance.map_file = grid->name().empty() ? "in-memory" : grid->name();
  out.run = cli::run_lifelong_on(out.instance, out.tasks, f, {}, std::cerr);
  return out;
}

std::string result_text(const LifelongOutcome& r) { return format_result(r.run.file, *r.instance.grid, r.run.extra); }

// The validator judges the result as its file says it (the reported
// tasks_finished, throughput and steps keys included), so it reads the text.
LifelongReport replay(const LifelongOutcome& r) {
  const ResultFile file = parse_result(result_text(r), "result", *r.instance.grid);
  return validate_lifelong_result(r.instance, file, r.tasks.cells);
}

py::tuple check(const LifelongOutcome& r) {
  const LifelongReport report = replay(r);
  if (!report.valid()) return py::make_tuple(false, report.violation->message);
  return py::make_tuple(true, "valid: agents=" + std::to_string(r.run.file.agents) + " steps=" +
                                  std::to_string(report.steps_count) +
                                  " tasks_finished=" + std::to_string(report.tasks_finished));
}

void write_view(const LifelongOutcome& r, const std::filesystem::path& path, const std::string& title) {
  const LifelongReport report = replay(r);
  // Each agent's task over time, as `mawpf view --tasks` shows it.
  const LifelongView view = cli::lifelong_view(r.instance.num_agents(), r.tasks.cells, report);
  const std::string name = title.empty() ? "lifelong on " + r.instance.map_file : title;
  cli::write_text_file(path.string(), render_viewer_html(r.run.file, *r.instance.grid, report.violation, name, &view));
}

py::dict stats(const LifelongOutcome& r) {
  py::dict out;
  for (const auto& [key, value] : r.run.extra) out[py::str(key)] = value;
  return out;
}

py::array_t<double> doubles(const std::vector<double>& values) {
  py::array_t<double> out(values.size());
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

py::array tasks_array(const TaskList& tasks, const Grid& grid) {
  py::array_t<std::int32_t> out({tasks.cells.size(), std::size_t{2}});
  auto view = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < tasks.cells.size(); ++k) {
    view(k, 0) = grid.x(tasks.cells[k]);
    view(k, 1) = grid.y(tasks.cells[k]);
  }
  return out;
}

}  // namespace

void bind_lifelong(py::module_& m) {
  using R = LifelongOutcome;
  py::class_<R> result(m, "LifelongResult", "The outcome of mawpf.lifelong: the fields of the SPEC 8 result file.");
  def_shared_result_properties(result, "Array (steps + 1, agents, 4): x, y, heading degrees, v; empty when not solved.");
  result.def_property_readonly("solved", [](const R& r) { return r.run.file.solved; },
                               "All steps planned and the plan valid (solved=1 in the file).")
      .def_property_readonly("steps", [](const R& r) { return static_cast<int>(r.run.result.step_ms.size()); })
      .def_property_readonly("tasks_finished", [](const R& r) { return r.run.result.tasks_finished; })
      .def_property_readonly("throughput", [](const R& r) {
        const auto steps = r.run.result.step_ms.size();
        return steps == 0 ? 0.0 : static_cast<double>(r.run.result.tasks_finished) / static_cast<double>(steps);
      })
      .def_property_readonly("finished_per_agent", [](const R& r) { return r.run.result.finished_per_agent; })
      .def_property_readonly("step_ms", [](const R& r) { return doubles(r.run.result.step_ms); },
                             "Planning time of every step, wall clock (ms).")
      .def_property_readonly("step_cpu_ms", [](const R& r) { return doubles(r.run.result.step_cpu_ms); },
                             "CPU time of the planning thread per step (ms).")
      .def_property_readonly("stuck_events", [](const R& r) { return r.run.result.stuck_events; })
      .def_property_readonly("stats", &stats, "The result file's further keys (throughput, step times, tables, ...).")
      .def_property_readonly("tasks", [](const R& r) { return tasks_array(r.tasks, *r.instance.grid); },
                             "Array (tasks, 2): the task cells x, y in file order.")
      .def("to_text", &result_text, "The SPEC 8 result file as text.")
      .def(
          "write", [](const R& r, const std::filesystem::path& path) { cli::write_text_file(path.string(), result_text(r)); },
          py::arg("path"), "Writes the SPEC 8 result file (as mawpf lifelong -o does).")
      .def("validate", &check, "The lifelong validator on this result and its tasks: (ok, message).")
      .def("write_viewer", &write_view, py::arg("path"), py::arg("title") = "",
           "Writes the viewer page with each agent's task (as mawpf view --tasks does).");

  m.def("_lifelong_files", &lifelong_files, py::arg("map"), py::arg("scen"), py::arg("agents"), py::arg("tasks"),
        py::arg("args"));
  m.def("_lifelong_memory", &lifelong_memory, py::arg("grid"), py::arg("starts"), py::arg("tasks"), py::arg("args"));
  m.def(
      "_load_tasks",
      [](const std::string& path, std::shared_ptr<Grid> grid) { return tasks_array(load_tasks(path, *grid), *grid); },
      py::arg("path"), py::arg("grid"));
  m.def(
      "_generate_tasks",
      [](std::shared_ptr<Grid> grid, int count, std::uint64_t seed, const std::string& output) {
        // The checks and calls of `mawpf gen-tasks` (cli_lifelong.cpp).
        if (count < 1) throw cli::UsageError("--count must be at least 1");
        TaskList tasks;
        {
          py::gil_scoped_release release;
          tasks.cells = generate_tasks(*grid, count, seed);
          if (!output.empty()) cli::write_text_file(output, format_tasks(*grid, tasks.cells));
        }
        return tasks_array(tasks, *grid);
      },
      py::arg("grid"), py::arg("count"), py::arg("seed"), py::arg("output"));
}

}  // namespace mawpf::python
