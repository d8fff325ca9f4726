#pragma once
// Small text helpers shared by the readers (map, scenario, result).
#include <cstdint>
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
// Strict numbers (no input is trusted): decimal digits with an optional sign,
// the whole word, in range of the type; no hex, no "10.0", no spaces.
std::optional<int> parse_int(std::string_view word);
std::optional<long long> parse_int64(std::string_view word);
// Unsigned 64-bit decimal (seeds): digits only, no sign, at most 2^64 - 1.
std::optional<std::uint64_t> parse_uint64(std::string_view word);
// A finite decimal number ("12", "-0.5", "1e3"): no hex floats, inf or nan.
std::optional<double> parse_double(std::string_view word);
// The offending text for an error line: quoted, at most kMaxQuoted
// characters of it, then "..." (a 300-digit number stays a short line).
constexpr std::size_t kMaxQuoted = 40;
std::string quote(std::string_view text);
// "'x'" for printable characters, "byte 0x1f" otherwise.
std::string describe_char(char c);

}  // namespace mawpf
