#include "mawpf/io/tasks.hpp"

#include <random>

#include "mawpf/io/text.hpp"
#include "mawpf/util/error.hpp"

namespace mawpf {

namespace {

bool skipped(const std::string& line) {
  const auto words = split_words(line);
  return words.empty() || words[0][0] == '#';
}

int parse_task_line(const std::string& line, int line_no, const std::string& file, const Grid& grid) {
  const auto words = split_words(line);
  if (words.size() != 2) {
    throw InputError(file, line_no, "expected 'x y', found " + std::to_string(words.size()) + " fields");
  }
  const auto x = parse_int(words[0]);
  const auto y = parse_int(words[1]);
  if (!x || !y) throw InputError(file, line_no, "x and y must be integers: " + quote(line));
  const std::string where = "task (" + std::to_string(*x) + "," + std::to_string(*y) + ")";
  if (!grid.inside(*x, *y)) throw InputError(file, line_no, where + " is outside the map");
  if (!grid.passable(*x, *y)) throw InputError(file, line_no, where + " is on a blocked cell");
  return grid.cell(*x, *y);
}

}  // namespace

TaskList parse_tasks(const std::string& text, const std::string& file, const Grid& grid) {
  const auto lines = split_lines(text);
  const auto header = lines.empty() ? std::vector<std::string>{} : split_words(lines[0]);
  if (header.size() != 2 || header[0] != "tasks" || header[1] != "1") {
    throw InputError(file, 1, "expected the header line 'tasks 1'");
  }
  TaskList tasks;
  tasks.file = file;
  for (std::size_t row = 1; row < lines.size(); ++row) {
    if (skipped(lines[row])) continue;
    const int line_no = static_cast<int>(row) + 1;
    tasks.cells.push_back(parse_task_line(lines[row], line_no, file, grid));
    tasks.lines.push_back(line_no);
  }
  return tasks;
}

TaskList load_tasks(const std::string& path, const Grid& grid) {
  return parse_tasks(read_file_text(path), path, grid);
}

std::vector<int> generate_tasks(const Grid& grid, int count, std::uint64_t seed) {
  const auto& comp = grid.components();
  std::vector<int> size;
  for (int c = 0; c < grid.num_cells(); ++c) {
    if (comp[c] < 0) continue;
    if (comp[c] >= static_cast<int>(size.size())) size.resize(comp[c] + 1, 0);
    ++size[comp[c]];
  }
  int largest = -1;
  for (int k = 0; k < static_cast<int>(size.size()); ++k) {
    if (largest < 0 || size[k] > size[largest]) largest = k;
  }
  std::vector<int> pool;
  for (int c = 0; c < grid.num_cells(); ++c) {
    if (largest >= 0 && comp[c] == largest) pool.push_back(c);
  }
  if (pool.size() < 2) throw InputError(grid.name(), 0, "the map's largest component has fewer than two cells");
  std::mt19937_64 rng(seed);
  std::vector<int> tasks;
  tasks.reserve(static_cast<std::size_t>(count));
  // rng() % size is portable across standard libraries (distributions are not);
  // a repeat of the previous cell is drawn again.
  while (static_cast<int>(tasks.size()) < count) {
    const int cell = pool[rng() % pool.size()];
    if (!tasks.empty() && tasks.back() == cell) continue;
    tasks.push_back(cell);
  }
  return tasks;
}

std::string format_tasks(const Grid& grid, const std::vector<int>& cells) {
  std::string out = "tasks 1\n";
  for (int c : cells) out += std::to_string(grid.x(c)) + " " + std::to_string(grid.y(c)) + "\n";
  return out;
}

}  // namespace mawpf
