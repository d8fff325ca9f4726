#pragma once
// Agent state (x, y, h, v) as a value type: cell is the vertex id y*width+x,
// heading is the index h in [0, 4*Trot), speed is v in [0, Vmax].
#include <compare>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace mawpf {

enum class FollowerMode : std::uint8_t { kForbid, kAllow };

struct ModelParams {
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

struct AgentStateHash {
  std::size_t operator()(const AgentState& s) const noexcept {
    std::uint64_t key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(s.cell)) << 16) |
                        (static_cast<std::uint64_t>(s.heading) << 8) | s.speed;
    key ^= key >> 33;
    key *= 0xff51afd7ed558ccdULL;
    key ^= key >> 33;
    return static_cast<std::size_t>(key);
  }
};

struct ConfigHash {
  std::size_t operator()(const Config& config) const noexcept {
    std::size_t seed = config.size();
    AgentStateHash state_hash;
    for (const auto& s : config) seed ^= state_hash(s) + 0x9e3779b97f4a7c15ULL + (seed << 6) + (seed >> 2);
    return seed;
  }
};

}  // namespace mawpf

template <>
struct std::hash<mawpf::AgentState> : mawpf::AgentStateHash {};
