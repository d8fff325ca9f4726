#pragma once
// Agent state (x, y, h, v) as a value type: cell is the vertex id y*width+x,
// heading is the index h in [0, 4*Trot), speed is v in [0, Vmax].
#include <compare>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mawpf/util/hash.hpp"

namespace mawpf {

enum class FollowerMode : std::uint8_t { kForbid, kAllow };

struct ModelParams {
  // The largest Vmax and Trot this build accepts (CLI, result files): states
  // keep heading (< 4*Trot) and speed in one byte each, and a step's cells
  // fit the small fixed loops of the footprint and the primitive tables.
  static constexpr int kMaxVmax = 16;
  static constexpr int kMaxTrot = 16;

  int vmax = 2;
  int trot = 2;
  FollowerMode follower = FollowerMode::kForbid;
  int num_headings() const { return 4 * trot; }
  bool is_cardinal(int heading) const { return heading % trot == 0; }
  // Cardinal direction index 0=E, 1=N, 2=W, 3=S; only meaningful when cardinal.
  int direction(int heading) const { return heading / trot; }
};

std::string to_string(FollowerMode mode);

struct AgentState {
  std::int32_t cell = 0;
  std::uint8_t heading = 0;
  std::uint8_t speed = 0;
  friend auto operator<=>(const AgentState&, const AgentState&) = default;
};

using Config = std::vector<AgentState>;
using Path = std::vector<AgentState>;

// The state as one word: cell, heading and speed in disjoint bits.
inline std::uint64_t state_word(const AgentState& s) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(s.cell)) << 16) |
         (static_cast<std::uint64_t>(s.heading) << 8) | s.speed;
}

struct AgentStateHash {
  std::size_t operator()(const AgentState& s) const noexcept {
    return static_cast<std::size_t>(mix64(state_word(s)));
  }
};

struct ConfigHash {
  std::size_t operator()(const Config& config) const noexcept {
    WordHasher h;
    for (const auto& s : config) h.add(state_word(s));
    return static_cast<std::size_t>(h.value());
  }
};

}  // namespace mawpf

template <>
struct std::hash<mawpf::AgentState> : mawpf::AgentStateHash {};
