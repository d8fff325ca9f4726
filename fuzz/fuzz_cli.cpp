// libFuzzer harness: the command-line parser and the commands behind it
// (SPEC 7). The input is split into arguments at newlines; the commands run
// in a private temporary folder holding a small map, scenario and result.
// Contained on purpose: '/' in arguments becomes '_' (no file outside that
// folder is read or written), and `solve` always gets `-t 0.05` (its own
// -t/--time-limit arguments are dropped) so no run waits for a long limit;
// likewise lifelong gets `--steps 3 --step-time 50` and gen-tasks `--count 20`.
// Every input must end with an exit code and at most an error line: a crash,
// a sanitizer report or an escaping exception is a find.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include "mawpf/cli/cli.hpp"

namespace {

void prepare_folder() {
  static bool ready = false;
  if (ready) return;
  ready = true;
  const auto dir = std::filesystem::temp_directory_path() / ("mawpf-fuzz-cli-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::filesystem::current_path(dir);
  std::ofstream("m.map") << "type octile\nheight 3\nwidth 6\nmap\n......\n.@@@@.\n......\n";
  std::ofstream("t.tasks") << "tasks 1\n5 0\n0 0\n5 2\n0 2\n3 0\n";
  std::ofstream("a.scen") << "version 1\n0\tm.map\t6\t3\t0\t0\t5\t2\t9\t0\t180\n0\tm.map\t6\t3\t5\t0\t0\t2\t9\t180\t0\n";
  std::vector<std::string> args = {"mawpf", "solve", "-m", "m.map", "-i", "a.scen", "-N", "2", "--solver", "pp",
                                   "-o", "r.txt"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  std::ostringstream out, err;
  mawpf::cli::run(static_cast<int>(argv.size()), argv.data(), out, err);
}

// Drops every `flag VALUE` / `flag=VALUE` of `names` from args and appends
// `flag fixed`, so that no input asks for a long run (a 10^7-step lifelong run
// or 6 * 10^7 tasks would be a timeout of the harness, not a fault).
void pin_flag(std::vector<std::string>& args, std::initializer_list<const char*> names, const std::string& fixed) {
  std::vector<std::string> kept;
  for (std::size_t i = 0; i < args.size(); ++i) {
    bool match = false;
    for (const char* name : names) {
      const std::string n = name;
      if (args[i] == n) {
        ++i;  // and its value
        match = true;
      } else if (args[i].rfind(n + "=", 0) == 0 || (n.size() == 2 && args[i].rfind(n, 0) == 0)) {
        match = true;
      }
      if (match) break;
    }
    if (!match) kept.push_back(args[i]);
  }
  kept.push_back(*names.begin());
  kept.push_back(fixed);
  args = kept;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  prepare_folder();
  std::vector<std::string> args = {"mawpf"};
  std::string current;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\n') {
      args.push_back(current);
      current.clear();
    } else {
      current += c == '/' ? '_' : c;
    }
  }
  args.push_back(current);
  const std::string command = args.size() > 1 ? args[1] : "";
  if (command == "solve") pin_flag(args, {"-t", "--time-limit"}, "0.05");
  if (command == "lifelong") {
    pin_flag(args, {"--steps"}, "3");
    pin_flag(args, {"--step-time"}, "50");
  }
  if (command == "gen-tasks") pin_flag(args, {"--count"}, "20");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  std::ostringstream out, err;
  const int code = mawpf::cli::run(static_cast<int>(argv.size()), argv.data(), out, err);
  if (code < 0 || code > 2) std::abort();  // SPEC 7: exit codes 0, 1, 2 only
  return 0;
}
