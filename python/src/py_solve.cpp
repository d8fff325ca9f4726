// mawpf.solve and mawpf.Result: `mawpf solve`'s parser and pipeline
// (src/cli/cli_solve.hpp) on an instance from files or from arrays.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "cli/cli_common.hpp"
#include "cli/cli_internal.hpp"
#include "mawpf/io/plan_export.hpp"
#include "mawpf/io/timed_trajectory.hpp"
#include "mawpf/validate/validator.hpp"

namespace mawpf::python {

cli::SolveFlags parse_solve_flags(const std::vector<std::string>& args, int agents) {
  cli::SolveFlags f;
  CLI::App app{"mawpf solve"};
  cli::add_solve_setup_flags(app, f);
  std::vector<const char*> argv = {"solve"};
  for (const auto& a : args) argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());  // CLI::ParseError -> ValueError
  f.agents = agents;
  cli::check_solve_flags(f);  // needs the parsed options, so before `app` goes
  f.solver_flags.clear();
  return f;
}

namespace {

SolveResult solve_files(const std::string& map, const std::string& scen, int agents,
                        const std::vector<std::string>& args) {
  cli::SolveFlags f = parse_solve_flags(args, agents);
  f.map = map;
  f.scen = scen;
  py::gil_scoped_release release;
  SolveResult out{{}, cli::load_solve_instance(f)};
  out.run = cli::run_solve_on(out.instance, f, std::cerr);
  return out;
}

SolveResult solve_memory(std::shared_ptr<Grid> grid, const py::array_t<double>& starts,
                         const py::array_t<double>& goals, const std::vector<std::string>& args) {
  const Scenario scenario = scenario_from_arrays(starts, goals, *grid);
  cli::SolveFlags f = parse_solve_flags(args, static_cast<int>(scenario.entries.size()));
  py::gil_scoped_release release;
  SolveResult out{{}, build_instance(grid, scenario, f.agents, f.model.to_params(), f.seed)};
  out.instance.map_file = grid->name().empty() ? "in-memory" : grid->name();
  out.run = cli::run_solve_on(out.instance, f, std::cerr);
  return out;
}

std::string result_text(const SolveResult& r) {
  return format_result(r.run.file, *r.instance.grid, r.run.extra);
}

py::tuple check(const SolveResult& r) {
  const ValidationReport report = validate_result(r.instance, r.run.file);
  if (!report.valid()) return py::make_tuple(false, report.violation->message);
  return py::make_tuple(true, "valid: agents=" + std::to_string(r.run.file.agents) +
                                  " solved=" + (r.run.file.solved ? "1" : "0") +
                                  " soc=" + std::to_string(report.soc) +
                                  " makespan=" + std::to_string(report.makespan));
}

void write_view(const SolveResult& r, const std::filesystem::path& path, const std::string& title) {
  const ValidationReport report = validate_result(r.instance, r.run.file);
  const std::string name = title.empty() ? r.run.file.solver + " on " + r.instance.map_file : title;
  cli::write_text_file(path.string(), render_viewer_html(r.run.file, *r.instance.grid, report.violation, name));
}

py::array timed(const SolveResult& r, double cell_size, double step_time) {
  const auto agents = timed_trajectories(r.run.file.plan, *r.instance.grid, r.instance.params(),
                                         TimedFrame{cell_size, step_time}, "result");
  const std::size_t steps = agents.empty() ? 0 : agents.front().size();
  py::array_t<double> out({agents.size(), steps, std::size_t{6}});
  auto view = out.mutable_unchecked<3>();
  for (std::size_t i = 0; i < agents.size(); ++i) {
    for (std::size_t t = 0; t < steps; ++t) {
      const TimedWaypoint& w = agents[i][t];
      const double fields[6] = {w.t, w.x, w.y, w.yaw, w.v, w.omega};
      for (std::size_t k = 0; k < 6; ++k) view(i, t, k) = fields[k];
    }
  }
  return out;
}

py::dict stats(const SolveResult& r) {
  py::dict out;
  for (const auto& [key, value] : r.run.extra) out[py::str(key)] = value;
  return out;
}

}  // namespace

void bind_solve(py::module_& m) {
  py::class_<SolveResult> result(m, "Result", "The outcome of mawpf.solve: the fields of the SPEC result file.");
  def_shared_result_properties(result, "Array (makespan + 1, agents, 4): x, y, heading degrees, v; empty when not solved.");
  result.def_property_readonly("solved", [](const SolveResult& r) { return r.run.file.solved; })
      .def_property_readonly("status", [](const SolveResult& r) { return to_string(r.run.status); })
      .def_property_readonly("soc", [](const SolveResult& r) { return r.run.file.soc; })
      .def_property_readonly("soc_lb", [](const SolveResult& r) { return r.run.file.soc_lb; })
      .def_property_readonly("makespan", [](const SolveResult& r) { return r.run.file.makespan; })
      .def_property_readonly("solver", [](const SolveResult& r) { return r.run.file.solver; })
      .def_property_readonly("stats", &stats, "The result file's further keys (status, seed, solver statistics).")
      .def_property_readonly(
          "goals", [](const SolveResult& r) { return config_array(r.instance.goals, *r.instance.grid, r.instance.params().trot); })
      .def("to_text", &result_text, "The SPEC result file as text.")
      .def(
          "write",
          [](const SolveResult& r, const std::filesystem::path& path) { cli::write_text_file(path.string(), result_text(r)); },
          py::arg("path"), "Writes the SPEC result file (as mawpf solve -o does).")
      .def("validate", &check, "The validator on this result: (ok, message).")
      .def("write_viewer", &write_view, py::arg("path"), py::arg("title") = "",
           "Writes the self-contained HTML viewer page (as mawpf view does).")
      .def("timed", &timed, py::arg("cell_size") = 1.0, py::arg("step_time") = 1.0,
           "Array (agents, makespan + 1, 6) of waypoints t, x, y, yaw, v, omega (REP 103 frame).");

  m.def("_solve_files", &solve_files, py::arg("map"), py::arg("scen"), py::arg("agents"), py::arg("args"));
  m.def("_solve_memory", &solve_memory, py::arg("grid"), py::arg("starts"), py::arg("goals"), py::arg("args"));
}

}  // namespace mawpf::python
