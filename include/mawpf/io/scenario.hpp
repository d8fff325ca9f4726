#pragma once
// MovingAI scenario files, with the MAWPF heading extension (SPEC 6):
// `bucket map width height sx sy gx gy optimal_length [s_theta g_theta]`.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mawpf/model/instance.hpp"

namespace mawpf {

struct ScenarioEntry {
  int line = 0;  // 1-based line in the file
  int bucket = 0;
  std::string map_name;
  int map_width = 0, map_height = 0;
  int sx = 0, sy = 0, gx = 0, gy = 0;
  double optimal_length = 0;
  std::optional<double> start_degrees, goal_degrees;  // absent in plain MovingAI lines
};

struct Scenario {
  std::string file;
  std::vector<ScenarioEntry> entries;
};

// Parses scenario text; throws InputError naming `file` and the line.
Scenario parse_scenario(const std::string& text, const std::string& file);
Scenario load_scenario(const std::string& path);

// Builds an instance from the first `num_agents` entries and checks it: map
// size matches, cells inside and passable, starts distinct, goals distinct,
// headings representable with Trot, each goal reachable. Plain 9-field lines
// get headings from `heading_seed` (docs/decisions.md, "Files"). Throws InputError.
Instance build_instance(std::shared_ptr<const Grid> grid, const Scenario& scenario, int num_agents,
                        ModelParams params, std::uint64_t heading_seed);

// Random instance as in `mawpf gen`: distinct starts, distinct goals, each goal
// in its start's component, headings uniform over {0, 90, 180, 270}.
// Throws InputError when the map has too few passable cells.
Instance generate_instance(std::shared_ptr<const Grid> grid, int num_agents, ModelParams params,
                           std::uint64_t seed);
// Writes the 11-field scenario; optimal_length is each agent's c*_i.
std::string format_scenario(const Instance& instance, const std::vector<int>& optimal_lengths);

}  // namespace mawpf
