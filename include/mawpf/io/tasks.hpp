#pragma once
// Lifelong task files (SPEC 8): first line `tasks 1`, then one task `x y`
// per line (a passable cell); blank lines and lines starting with '#' are
// skipped. Tasks are handed out in file order (see SPEC 8).
#include <cstdint>
#include <string>
#include <vector>

#include "mawpf/model/grid.hpp"

namespace mawpf {

struct TaskList {
  std::string file;
  std::vector<int> cells;  // task k's cell (vertex id), in file order
  std::vector<int> lines;  // task k's 1-based line in the file
};

// Parses task text against `grid`; throws InputError naming `file` and the
// line for a missing header, a malformed line, a cell outside the map or on a
// blocked cell.
TaskList parse_tasks(const std::string& text, const std::string& file, const Grid& grid);
TaskList load_tasks(const std::string& path, const Grid& grid);

// `count` tasks drawn uniformly over the passable cells of the largest
// 4-connected component (ties: the component of the lowest cell id), no two
// consecutive tasks on the same cell. Same seed, same list. Throws InputError
// when that component has fewer than two cells.
std::vector<int> generate_tasks(const Grid& grid, int count, std::uint64_t seed);
std::string format_tasks(const Grid& grid, const std::vector<int>& cells);

}  // namespace mawpf
