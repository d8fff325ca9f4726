#pragma once
// The one hash mixer of the project, and a word-by-word accumulator on top of
// it, for hash tables (the A* seen maps, the reservation table, LaCAM's
// explored set) and for PIBT's seeded tie-breaks. Hash-table users depend on
// the spread only; PIBT's plans depend on the exact values, so mix64 must not
// change (it is splitmix64's output function, Steele, Lea and Flood 2014).
#include <cstdint>

namespace mawpf {

constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// A number in [0, n) from a 64-bit hash, by multiply and shift instead of a
// division (Lemire 2019): x % n cost PIBT's tie-breaks a division per draw.
// (__extension__: the 128-bit type is a GCC/Clang extension, -Wpedantic.)
__extension__ using Uint128 = unsigned __int128;
constexpr std::uint64_t below(std::uint64_t x, std::uint64_t n) {
  return static_cast<std::uint64_t>((static_cast<Uint128>(x) * n) >> 64);
}

// Hash of a sequence of words: one cheap multiply per word (FNV-1a on whole
// words), mixed once at the end so that every input bit reaches the low bits
// that a power-of-two table uses.
class WordHasher {
 public:
  void add(std::uint64_t word) { h_ = (h_ ^ word) * 0x100000001b3ULL; }
  std::uint64_t value() const { return mix64(h_); }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

}  // namespace mawpf
