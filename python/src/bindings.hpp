#pragma once
// Internal to the Python extension _mawpf: one bind_* function per file, and
// the conversions between numpy arrays and the library's value types.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "cli/cli_solve.hpp"
#include "mawpf/model/grid.hpp"
#include "mawpf/io/scenario.hpp"
#include "mawpf/model/instance.hpp"

namespace mawpf::python {

namespace py = pybind11;

void bind_grid(py::module_& m);      // py_grid.cpp: Grid, generate
void bind_solve(py::module_& m);     // py_solve.cpp: solve, Result
void bind_commands(py::module_& m);  // py_commands.cpp: validate and the other CLI commands
void bind_lifelong(py::module_& m);  // py_lifelong.cpp: lifelong, LifelongResult, generate_tasks

// States as rows (x, y, heading degrees, v): int32 when every heading of the
// model is a whole number of degrees (90 % Trot == 0), else float64.
// `agents` sets the shape of an empty plan (0, agents, 4).
py::array states_array(const std::vector<Config>& plan, std::size_t agents, const Grid& grid, int trot);
py::array config_array(const Config& config, const Grid& grid, int trot);

// A scenario from arrays of rows (x, y) or (x, y, heading degrees), one per
// agent, checked later by build_instance like a file's lines (row i+1 = agent i).
Scenario scenario_from_arrays(const py::array_t<double>& starts, const py::array_t<double>& goals,
                              const Grid& grid);

// `mawpf solve`'s setup flags (everything but -m, -i, -N, -o) parsed from
// `args` by the CLI's own parser, checked for `agents` agents. ValueError with
// the CLI's message on any fault.
cli::SolveFlags parse_solve_flags(const std::vector<std::string>& args, int agents);

// The properties that mawpf.Result and mawpf.LifelongResult read the same
// way, from `run.file` (the result file's fields) and `instance`; R is
// SolveResult or the lifelong outcome. `plan_doc` names the plan's length.
template <class R>
void def_shared_result_properties(py::class_<R>& cls, const char* plan_doc) {
  cls.def_property_readonly("comp_time_ms", [](const R& r) { return r.run.file.comp_time_ms; })
      .def_property_readonly("agents", [](const R& r) { return r.run.file.agents; })
      .def_property_readonly("vmax", [](const R& r) { return r.instance.params().vmax; })
      .def_property_readonly("trot", [](const R& r) { return r.instance.params().trot; })
      .def_property_readonly("follower", [](const R& r) { return to_string(r.instance.params().follower); })
      .def_property_readonly("grid", [](const R& r) { return std::const_pointer_cast<Grid>(r.instance.grid); })
      .def_property_readonly(
          "plan",
          [](const R& r) {
            return states_array(r.run.file.plan, r.run.file.starts.size(), *r.instance.grid, r.instance.params().trot);
          },
          plan_doc)
      .def_property_readonly(
          "starts", [](const R& r) { return config_array(r.instance.starts, *r.instance.grid, r.instance.params().trot); });
}

// A solve's outcome: the run (result file fields and extra keys) and its instance.
struct SolveResult {
  cli::SolveRun run;
  Instance instance;
};

}  // namespace mawpf::python
