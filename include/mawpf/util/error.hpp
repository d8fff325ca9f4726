#pragma once
// Errors about bad input. Every one names the file, the line (0 when the fault
// is not tied to a line) and what is wrong, so that the CLI can print exactly
// one line and exit with code 2.
#include <stdexcept>
#include <string>

namespace mawpf {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, const std::string& what)
      : std::runtime_error(format(file, line, what)), file_(std::move(file)), line_(line) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  static std::string format(const std::string& file, int line, const std::string& what) {
    if (line > 0) return file + ":" + std::to_string(line) + ": " + what;
    return file + ": " + what;
  }
  std::string file_;
  int line_;
};

}  // namespace mawpf
