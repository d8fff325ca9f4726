#pragma once
// Strict numeric flags (issue 11): CLI11 transforms that judge a flag's text
// with the readers' own parsers (decimal only, in range, finite) and hand
// CLI11 a canonical decimal, so that CLI11's own conversion (which reads
// "010" as octal and "0x10" as hex) never sees anything else. The error line
// quotes at most kMaxQuoted characters of the text.
#include <CLI/CLI.hpp>

namespace mawpf::cli {

// A decimal integer in [lo, hi].
CLI::Validator strict_int(long long lo, long long hi);
// A 64-bit unsigned decimal (seeds): no sign, no exponent, at most 2^64 - 1.
CLI::Validator strict_seed();
// A finite number of seconds > 0 (-t): "inf", "1e309" and "nan" are refused.
CLI::Validator strict_seconds();
// A finite decimal number in [lo, hi] (weights, shares).
CLI::Validator strict_double(double lo, double hi);
// An on/off switch: 1, 0, true or false (CLI11 alone reads any nonzero
// integer as true, so "2" or "-1" would pass unnoticed).
CLI::Validator strict_switch();
// A finite number > 0 in `unit` (milliseconds, metres, ...), as strict_seconds.
CLI::Validator strict_positive(const std::string& unit);

}  // namespace mawpf::cli
