// libFuzzer harness: the command-line parser and the commands behind it
// (SPEC 7). The input is split into arguments at newlines; the commands run
// in a private temporary folder holding a small map, scenario and result.
// Contained on purpose: '/' in arguments becomes '_' (no file outside that
// folder is read or written), and `solve` always gets `-t 0.05` (its own
// -t/--time-limit arguments are dropped) so no run waits for a long limit.
// Every input must end with an exit code and at most an error line: a crash,
// a sanitizer report or an escaping exception is a find.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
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
  std::ofstream("a.scen") << "version 1\n0\tm.map\t6\t3\t0\t0\t5\t2\t9\t0\t180\n0\tm.map\t6\t3\t5\t0\t0\t2\t9\t180\t0\n";
  std::vector<std::string> args = {"mawpf", "solve", "-m", "m.map", "-i", "a.scen", "-N", "2", "--solver", "pp",
                                   "-o", "r.txt"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  std::ostringstream out, err;
  mawpf::cli::run(static_cast<int>(argv.size()), argv.data(), out, err);
}

bool is_time_flag(const std::string& a) {
  return a.rfind("-t", 0) == 0 || a.rfind("--time-limit", 0) == 0;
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
  if (args.size() > 1 && args[1] == "solve") {
    std::vector<std::string> kept;
    for (std::size_t i = 0; i < args.size(); ++i) {
      if (is_time_flag(args[i])) {
        if (args[i] == "-t" || args[i] == "--time-limit") ++i;  // and its value
        continue;
      }
      kept.push_back(args[i]);
    }
    kept.push_back("-t");
    kept.push_back("0.05");
    args = kept;
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  std::ostringstream out, err;
  const int code = mawpf::cli::run(static_cast<int>(argv.size()), argv.data(), out, err);
  if (code < 0 || code > 2) std::abort();  // SPEC 7: exit codes 0, 1, 2 only
  return 0;
}
