#include "cli/cli_numbers.hpp"

#include <cctype>
#include <cstdio>

#include "mawpf/io/text.hpp"

namespace mawpf::cli {

CLI::Validator strict_int(long long lo, long long hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        const auto value = parse_int64(text);
        if (!value || *value < lo || *value > hi) return "must be a decimal integer in " + range + ", got " + quote(text);
        text = std::to_string(*value);
        return {};
      },
      "INT in " + range);
}

CLI::Validator strict_switch() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text == "1" || text == "true") {
          text = "1";
        } else if (text == "0" || text == "false") {
          text = "0";
        } else {
          return "must be 1, 0, true or false, got " + quote(text);
        }
        return {};
      },
      "0|1");
}

CLI::Validator strict_seed() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto value = parse_uint64(text);
        if (!value) return "must be a decimal integer in [0, 18446744073709551615], got " + quote(text);
        text = std::to_string(*value);
        return {};
      },
      "UINT64");
}

CLI::Validator strict_double(double lo, double hi) {
  char range[80];
  std::snprintf(range, sizeof range, "[%g, %g]", lo, hi);
  const std::string text_range = range;
  return CLI::Validator(
      [lo, hi, text_range](std::string& text) -> std::string {
        const auto value = parse_double(text);
        if (!value || *value < lo || *value > hi) return "must be a finite number in " + text_range + ", got " + quote(text);
        char canonical[40];
        std::snprintf(canonical, sizeof canonical, "%.17g", *value);
        text = canonical;
        return {};
      },
      "NUMBER in " + text_range);
}

CLI::Validator strict_positive(const std::string& unit) {
  std::string upper = unit;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return CLI::Validator(
      [unit](std::string& text) -> std::string {
        const auto value = parse_double(text);
        if (!value || !(*value > 0)) return "must be a finite number of " + unit + " > 0, got " + quote(text);
        char canonical[40];
        std::snprintf(canonical, sizeof canonical, "%.17g", *value);
        text = canonical;
        return {};
      },
      upper + " > 0");
}

CLI::Validator strict_seconds() { return strict_positive("seconds"); }

}  // namespace mawpf::cli
