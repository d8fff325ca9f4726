// The extension module mawpf._mawpf (python/mawpf/__init__.py wraps it).
#include <CLI/CLI.hpp>

#include "bindings.hpp"
#include "cli/cli_internal.hpp"
#include "mawpf/util/error.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_mawpf, m) {
  m.doc() = "mawpf: multi-agent warehouse pathfinding for differential-drive AGVs (C++ core)";
  // Bad input: ValueError carrying the CLI's one-line message (without "error: ").
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const mawpf::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const mawpf::cli::UsageError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const CLI::Error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  mawpf::python::bind_grid(m);
  mawpf::python::bind_solve(m);
  mawpf::python::bind_commands(m);
  mawpf::python::bind_lifelong(m);
}
