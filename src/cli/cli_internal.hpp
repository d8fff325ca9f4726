#pragma once
// Internal to the CLI: one function per subcommand, each registering its
// flags on a CLI11 subcommand and returning the action to run after parsing.
#include <CLI/CLI.hpp>
#include <functional>
#include <iosfwd>
#include <string>

namespace mawpf::cli {

struct Streams {
  std::ostream& out;
  std::ostream& err;
};

// Bad options discovered after parsing (values out of range, flags that do
// not apply to the chosen solver): exit code 2, one line.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

using Action = std::function<int(Streams)>;

Action add_gen(CLI::App& app);
Action add_solve(CLI::App& app);
Action add_validate(CLI::App& app);
Action add_view(CLI::App& app);
Action add_export(CLI::App& app);
Action add_lifelong(CLI::App& app);
Action add_gen_tasks(CLI::App& app);

}  // namespace mawpf::cli
