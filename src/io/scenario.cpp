#include "mawpf/io/scenario.hpp"

#include <cstdio>
#include <random>
#include <unordered_map>

#include "mawpf/util/error.hpp"
#include "mawpf/io/text.hpp"

namespace mawpf {

namespace {

ScenarioEntry parse_entry(const std::string& line, int line_no, const std::string& file) {
  const auto fields = line.find('\t') != std::string::npos ? split_tabs(line) : split_words(line);
  if (fields.size() != 9 && fields.size() != 11) {
    throw InputError(file, line_no, "expected 9 or 11 tab-separated fields, found " +
                                        std::to_string(fields.size()));
  }
  ScenarioEntry e;
  e.line = line_no;
  e.map_name = fields[1];
  int* ints[] = {&e.bucket, nullptr, &e.map_width, &e.map_height, &e.sx, &e.sy, &e.gx, &e.gy};
  const char* names[] = {"bucket", "map", "width", "height", "start x", "start y", "goal x", "goal y"};
  for (int k = 0; k < 8; ++k) {
    if (ints[k] == nullptr) continue;
    const auto value = parse_int(fields[k]);
    if (!value) throw InputError(file, line_no, std::string(names[k]) + " is not an integer: " + quote(fields[k]));
    *ints[k] = *value;
  }
  const auto optimal = parse_double(fields[8]);
  if (!optimal) throw InputError(file, line_no, "optimal length is not a number: " + quote(fields[8]));
  e.optimal_length = *optimal;
  if (fields.size() == 11) {
    e.start_degrees = parse_double(fields[9]);
    e.goal_degrees = parse_double(fields[10]);
    if (!e.start_degrees || !e.goal_degrees) {
      throw InputError(file, line_no, "headings must be numbers in degrees");
    }
  }
  return e;
}

}  // namespace

Scenario parse_scenario(const std::string& text, const std::string& file) {
  const auto lines = split_lines(text);
  if (lines.empty() || split_words(lines[0]).empty() || split_words(lines[0])[0] != "version") {
    throw InputError(file, 1, "expected a 'version' line");
  }
  Scenario scenario{file, {}};
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (split_words(lines[i]).empty()) continue;  // blank lines (e.g. at the end)
    scenario.entries.push_back(parse_entry(lines[i], static_cast<int>(i) + 1, file));
  }
  return scenario;
}

Scenario load_scenario(const std::string& path) { return parse_scenario(read_file_text(path), path); }

namespace {

int checked_cell(const Grid& grid, int x, int y, const char* what, const ScenarioEntry& e,
                 const std::string& file) {
  const std::string where = std::string(what) + " (" + std::to_string(x) + "," + std::to_string(y) + ")";
  if (!grid.inside(x, y)) throw InputError(file, e.line, where + " is outside the map");
  if (!grid.passable(x, y)) throw InputError(file, e.line, where + " is on a blocked cell");
  return grid.cell(x, y);
}

std::uint8_t checked_heading(std::optional<double> degrees, std::mt19937_64& rng, int trot,
                             const char* what, const ScenarioEntry& e, const std::string& file) {
  // The draw happens for every agent so that a file mixing both kinds of lines
  // still gets the same headings for the plain ones.
  const int drawn = static_cast<int>(rng() % 4) * trot;
  if (!degrees) return static_cast<std::uint8_t>(drawn);
  const int heading = heading_from_degrees(*degrees, trot);
  if (heading < 0) {
    // %g: a heading of 1e300 is printed as "1e+300", not as 301 digits.
    char text[32];
    std::snprintf(text, sizeof text, "%g", *degrees);
    throw InputError(file, e.line, std::string(what) + " heading " + text +
                                       " is not a multiple of 90/Trot in [0, 360)");
  }
  return static_cast<std::uint8_t>(heading);
}

}  // namespace

Instance build_instance(std::shared_ptr<const Grid> grid, const Scenario& scenario, int num_agents,
                        ModelParams params, std::uint64_t heading_seed) {
  const std::string& file = scenario.file;
  if (num_agents > static_cast<int>(scenario.entries.size())) {
    const int last = scenario.entries.empty() ? 1 : scenario.entries.back().line;
    throw InputError(file, last, "-N " + std::to_string(num_agents) + " agents requested but the scenario has only " +
                                     std::to_string(scenario.entries.size()));
  }
  std::mt19937_64 rng(heading_seed);
  Config starts, goals;
  std::unordered_map<int, int> start_owner, goal_owner;  // cell -> line
  const auto& components = grid->components();
  for (int i = 0; i < num_agents; ++i) {
    const ScenarioEntry& e = scenario.entries[i];
    if (e.map_width != grid->width() || e.map_height != grid->height()) {
      throw InputError(file, e.line, "scenario is for a " + std::to_string(e.map_width) + "x" +
                                         std::to_string(e.map_height) + " map, but the map is " +
                                         std::to_string(grid->width()) + "x" + std::to_string(grid->height()));
    }
    const int s = checked_cell(*grid, e.sx, e.sy, "start", e, file);
    const int g = checked_cell(*grid, e.gx, e.gy, "goal", e, file);
    const auto sh = checked_heading(e.start_degrees, rng, params.trot, "start", e, file);
    const auto gh = checked_heading(e.goal_degrees, rng, params.trot, "goal", e, file);
    if (auto [it, fresh] = start_owner.emplace(s, e.line); !fresh) {
      throw InputError(file, e.line, "agent " + std::to_string(i) + " starts on the same cell as the agent on line " +
                                         std::to_string(it->second));
    }
    if (auto [it, fresh] = goal_owner.emplace(g, e.line); !fresh) {
      throw InputError(file, e.line, "agent " + std::to_string(i) + " has the same goal cell as the agent on line " +
                                         std::to_string(it->second));
    }
    if (components[s] != components[g]) {
      throw InputError(file, e.line, "goal of agent " + std::to_string(i) + " is not reachable from its start");
    }
    starts.push_back(AgentState{s, sh, 0});
    goals.push_back(AgentState{g, gh, 0});
  }
  Instance instance = make_instance(std::move(grid), params, std::move(starts), std::move(goals));
  instance.scen_file = file;
  return instance;
}

Instance generate_instance(std::shared_ptr<const Grid> grid, int num_agents, ModelParams params,
                           std::uint64_t seed) {
  std::vector<int> cells;
  for (int c = 0; c < grid->num_cells(); ++c) {
    if (grid->passable(c)) cells.push_back(c);
  }
  if (num_agents > static_cast<int>(cells.size())) {
    throw InputError(grid->name(), 0, "map has only " + std::to_string(cells.size()) +
                                          " passable cells for " + std::to_string(num_agents) + " agents");
  }
  std::mt19937_64 rng(seed);
  // Partial Fisher-Yates with rng() % k: portable across standard libraries.
  auto draw_distinct = [&](std::vector<int> pool) {
    for (int i = 0; i < num_agents; ++i) {
      const auto j = i + static_cast<int>(rng() % (pool.size() - i));
      std::swap(pool[i], pool[j]);
    }
    pool.resize(num_agents);
    return pool;
  };
  const std::vector<int> start_cells = draw_distinct(cells);
  // Goals: per component, a random permutation of that component's cells, so
  // every goal is reachable and goals stay distinct.
  const auto& comp = grid->components();
  std::unordered_map<int, std::vector<int>> pool_of;
  for (int c : cells) pool_of[comp[c]].push_back(c);
  std::unordered_map<int, std::size_t> used_of;
  Config starts, goals;
  for (int i = 0; i < num_agents; ++i) {
    auto& pool = pool_of[comp[start_cells[i]]];
    auto& used = used_of[comp[start_cells[i]]];
    const auto j = used + static_cast<std::size_t>(rng() % (pool.size() - used));
    std::swap(pool[used], pool[j]);
    const int goal = pool[used++];
    const auto sh = static_cast<std::uint8_t>((rng() % 4) * params.trot);
    const auto gh = static_cast<std::uint8_t>((rng() % 4) * params.trot);
    starts.push_back(AgentState{start_cells[i], sh, 0});
    goals.push_back(AgentState{goal, gh, 0});
  }
  return make_instance(std::move(grid), params, std::move(starts), std::move(goals));
}

std::string format_scenario(const Instance& instance, const std::vector<int>& optimal_lengths) {
  const Grid& grid = *instance.grid;
  std::string map_name = instance.map_file;
  if (const auto slash = map_name.find_last_of('/'); slash != std::string::npos) map_name = map_name.substr(slash + 1);
  std::string out = "version 1\n";
  for (int i = 0; i < instance.num_agents(); ++i) {
    const auto& s = instance.starts[i];
    const auto& g = instance.goals[i];
    out += "0\t" + map_name + "\t" + std::to_string(grid.width()) + "\t" + std::to_string(grid.height()) + "\t" +
           std::to_string(grid.x(s.cell)) + "\t" + std::to_string(grid.y(s.cell)) + "\t" +
           std::to_string(grid.x(g.cell)) + "\t" + std::to_string(grid.y(g.cell)) + "\t" +
           std::to_string(optimal_lengths[i]) + "\t" + format_degrees(s.heading, instance.params().trot) + "\t" +
           format_degrees(g.heading, instance.params().trot) + "\n";
  }
  return out;
}

}  // namespace mawpf
