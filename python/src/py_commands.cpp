// The command line in process: mawpf.validate (and anything else that is
// exactly a CLI command) runs `mawpf ...` itself, so the verdict and the
// messages are the CLI's by construction.
#include <sstream>

#include "bindings.hpp"
#include "mawpf/cli/cli.hpp"

namespace mawpf::python {

namespace {

py::tuple run_cli(const std::vector<std::string>& args) {
  std::vector<std::string> owned = {"mawpf"};
  owned.insert(owned.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : owned) argv.push_back(a.data());
  std::ostringstream out, err;
  int code = 0;
  {
    py::gil_scoped_release release;
    code = cli::run(static_cast<int>(argv.size()), argv.data(), out, err);
  }
  return py::make_tuple(code, out.str(), err.str());
}

}  // namespace

void bind_commands(py::module_& m) {
  m.def("_run_cli", &run_cli, py::arg("args"),
        "Runs `mawpf ARGS...` in process: (exit code, standard output, standard error).");
}

}  // namespace mawpf::python
