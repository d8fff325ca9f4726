#include "mawpf/cli/cli.hpp"

#include <algorithm>
#include <iostream>
#include <set>

#include "cli/cli_internal.hpp"
#include "mawpf/io/text.hpp"
#include "mawpf/util/error.hpp"

namespace mawpf::cli {

namespace {

// CLI11's own messages quote the offending argument whole ("not expected:
// <10 MB>"): words longer than twice kMaxQuoted are cut to kMaxQuoted.
std::string clip_long_words(const std::string& message) {
  std::string out;
  std::size_t i = 0;
  while (i < message.size()) {
    const std::size_t end = std::min(message.find(' ', i), message.size());
    const std::string_view word(message.data() + i, end - i);
    out += word.size() > 2 * kMaxQuoted ? std::string(word.substr(0, kMaxQuoted)) + "..." : std::string(word);
    if (end < message.size()) out += ' ';
    i = end + 1;
  }
  return out;
}

}  // namespace

int run(int argc, char** argv) { return run(argc, argv, std::cout, std::cerr); }

int run(int argc, char** argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"mawpf: multi-agent warehouse pathfinding for differential-drive AGVs"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "mawpf 0.1.0");
  CLI::App* gen = app.add_subcommand("gen", "generate a random instance (scenario file)");
  CLI::App* solve = app.add_subcommand("solve", "solve an instance and write a result file");
  CLI::App* validate = app.add_subcommand("validate", "check a result file against the model");
  CLI::App* view = app.add_subcommand("view", "write a self-contained HTML viewer of a result file");
  CLI::App* exporter = app.add_subcommand("export", "export a plan as JSON or for mapf-visualizer");
  CLI::App* lifelong = app.add_subcommand("lifelong", "run a lifelong fleet: tasks handed out as agents finish");
  CLI::App* gen_tasks = app.add_subcommand("gen-tasks", "generate a random lifelong task file");
  const Action gen_action = add_gen(*gen);
  const Action solve_action = add_solve(*solve);
  const Action validate_action = add_validate(*validate);
  const Action view_action = add_view(*view);
  const Action export_action = add_export(*exporter);
  const Action lifelong_action = add_lifelong(*lifelong);
  const Action gen_tasks_action = add_gen_tasks(*gen_tasks);
  const std::set<std::string> commands = {"gen", "solve", "validate", "view", "export", "lifelong", "gen-tasks"};
  if (argc > 1 && argv[1][0] != '-' && !commands.count(argv[1])) {
    err << "error: unknown command " << quote(argv[1])
        << " (commands: gen, solve, validate, view, export, lifelong, gen-tasks)\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version: CLI11 prints the right page
    return app.exit(e, out, err);
  } catch (const CLI::ParseError& e) {
    // One line: CLI11 messages are single sentences.
    err << "error: " << clip_long_words(e.what()) << " (see mawpf --help)\n";
    return 2;
  }
  const Streams streams{out, err};
  try {
    if (gen->parsed()) return gen_action(streams);
    if (solve->parsed()) return solve_action(streams);
    if (view->parsed()) return view_action(streams);
    if (exporter->parsed()) return export_action(streams);
    if (lifelong->parsed()) return lifelong_action(streams);
    if (gen_tasks->parsed()) return gen_tasks_action(streams);
    return validate_action(streams);
  } catch (const InputError& e) {
    err << "error: " << e.what() << "\n";
    return 2;
  } catch (const UsageError& e) {
    err << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    err << "error: out of memory\n";
    return 2;
  } catch (const std::exception& e) {
    // Never an abort: anything else that escapes a command is one line too.
    err << "error: " << clip_long_words(e.what()) << "\n";
    return 2;
  }
}

}  // namespace mawpf::cli
