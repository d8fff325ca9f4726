#include "mawpf/io/text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace mawpf {

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    std::size_t stop = end;
    if (stop > begin && text[stop - 1] == '\r') --stop;
    lines.emplace_back(text.substr(begin, stop - begin));
    begin = end + 1;
  }
  return lines;
}

std::vector<std::string> split_words(std::string_view line) {
  std::vector<std::string> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
    if (j > i) words.emplace_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

std::vector<std::string> split_tabs(std::string_view line) {
  std::vector<std::string> fields;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = line.find('\t', begin);
    if (end == std::string_view::npos) {
      fields.emplace_back(line.substr(begin));
      return fields;
    }
    fields.emplace_back(line.substr(begin, end - begin));
    begin = end + 1;
  }
}

namespace {

template <class T>
std::optional<T> parse_decimal(std::string_view word, bool allow_sign) {
  if (word.empty()) return std::nullopt;
  const char* first = word.data();
  const char* last = word.data() + word.size();
  if (*first == '+' && allow_sign) ++first;
  // from_chars takes a '-' itself: never after a '+' ("+-1"), never for seeds.
  if (first == last || (*first == '-' && (!allow_sign || first != word.data()))) return std::nullopt;
  T value{};
  const auto [ptr, ec] = std::from_chars(first, last, value, 10);
  if (ec != std::errc() || ptr != last) return std::nullopt;
  return value;
}

}  // namespace

std::optional<int> parse_int(std::string_view word) { return parse_decimal<int>(word, true); }
std::optional<long long> parse_int64(std::string_view word) { return parse_decimal<long long>(word, true); }
std::optional<std::uint64_t> parse_uint64(std::string_view word) {
  return parse_decimal<std::uint64_t>(word, false);
}

std::optional<double> parse_double(std::string_view word) {
  if (word.empty() || word.size() > 64) return std::nullopt;
  // strtod alone would also take "0x1p3", "inf", "nan" and leading spaces.
  const bool decimal = std::all_of(word.begin(), word.end(), [](char c) {
    return (c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.' || c == 'e' || c == 'E';
  });
  if (!decimal) return std::nullopt;
  const std::string copy(word);
  char* end = nullptr;
  const double value = std::strtod(copy.c_str(), &end);
  if (end != copy.c_str() + copy.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::string quote(std::string_view text) {
  if (text.size() <= kMaxQuoted) return "'" + std::string(text) + "'";
  return "'" + std::string(text.substr(0, kMaxQuoted)) + "...' (" + std::to_string(text.size()) + " characters)";
}

std::string describe_char(char c) {
  const auto byte = static_cast<unsigned char>(c);
  if (byte >= 0x20 && byte < 0x7f) return std::string("'") + c + "'";
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "byte 0x%02x", byte);
  return buffer;
}

}  // namespace mawpf
