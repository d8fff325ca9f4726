#pragma once
// Per-solver parameters. Each default is written here once; the CLI binds its
// flags to these fields and prints these values as its defaults.
#include <cstdint>
#include <string>

namespace mawpf {

struct PpParams {
  // Agents are planned in decreasing order of c*_i (ties: lower index first).
  // With `restarts`, a failed order is replaced by a random one (from the
  // solver's seeded generator) until the deadline.
  bool restarts = false;
};

enum class PibtVariant : std::uint8_t { kMultiStep, kClassic };

struct PibtParams {
  int horizon = 6;          // L: steps of each candidate horizon path
  bool prune = true;        // keep one candidate per (first, last) state pair
  bool division_sort = true;
  int sort_k = 16;          // K of division sort
  PibtVariant variant = PibtVariant::kMultiStep;
};

struct LacamParams {
  bool macro = false;  // commit all L configurations per expansion instead of one
};

struct Lns2Params {
  std::string neighborhood = "adaptive";
  int neighbor_size = 8;
  bool refine = false;
};

struct SolverParams {
  PpParams pp;
  PibtParams pibt;
  LacamParams lacam;
  Lns2Params lns2;
};

}  // namespace mawpf
