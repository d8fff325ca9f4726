#pragma once
// The result file (SPEC 6): key=value lines, then `solution=` and one
// configuration per line.
#include <map>
#include <string>
#include <vector>

#include "mawpf/model/grid.hpp"
#include "mawpf/model/state.hpp"

namespace mawpf {

// A result file as read, states already converted to the dense cell/heading
// representation of the model given by vmax/trot.
struct ResultFile {
  int agents = 0;
  std::string map_file;
  std::string solver;
  bool solved = false;
  // A lifelong result (SPEC 8, key lifelong=1): no goals, soc, soc_lb or
  // makespan; the lifelong keys (steps, tasks_finished, ...) are in `keys`.
  bool lifelong = false;
  long long soc = 0;
  long long soc_lb = 0;
  long long makespan = 0;
  double comp_time_ms = 0;
  ModelParams params;
  Config starts;
  Config goals;
  std::vector<Config> plan;
  std::map<std::string, std::string> keys;  // every key as read, known ones included
  std::map<std::string, int> key_lines;     // key -> 1-based line
  int solution_first_line = 0;              // line of "0:..." (0 when absent)
};

// "12.345": milliseconds as the result file writes them (comp_time, read_time).
std::string format_milliseconds(double ms);

// Writes a result file. `extra` holds the further key=value lines.
std::string format_result(const ResultFile& result, const Grid& grid,
                          const std::vector<std::pair<std::string, std::string>>& extra);

// Parses result text against `grid` (for x,y -> cell). Throws InputError with
// file and line for anything malformed (missing keys, bad states, cells
// outside the map, wrong number of agents per line, headings not on the
// Trot grid). It does not judge the plan: that is the validator's job.
ResultFile parse_result(const std::string& text, const std::string& file, const Grid& grid);
ResultFile load_result(const std::string& path, const Grid& grid);

}  // namespace mawpf
