#pragma once
// Small text helpers shared by the readers (map, scenario, result).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mawpf {

// Splits on LF, dropping one trailing CR per line; a missing final newline is fine.
std::vector<std::string> split_lines(const std::string& text);
// Splits on runs of spaces and tabs.
std::vector<std::string> split_words(std::string_view line);
// Splits on single tab characters (empty fields kept).
std::vector<std::string> split_tabs(std::string_view line);
std::optional<int> parse_int(std::string_view word);
std::optional<double> parse_double(std::string_view word);
// "'x'" for printable characters, "byte 0x1f" otherwise.
std::string describe_char(char c);

}  // namespace mawpf
