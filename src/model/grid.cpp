#include "mawpf/model/grid.hpp"

#include <algorithm>

#include "mawpf/util/error.hpp"
#include "mawpf/io/file_safety.hpp"
#include "mawpf/io/text.hpp"

namespace mawpf {

Grid::Grid(int width, int height, std::vector<std::uint8_t> passable, std::string name)
    : width_(width), height_(height), passable_(std::move(passable)), name_(std::move(name)) {}

int Grid::num_passable() const {
  return static_cast<int>(std::count(passable_.begin(), passable_.end(), std::uint8_t{1}));
}

const std::vector<int>& Grid::components() const {
  if (!components_.empty() || num_cells() == 0) return components_;
  components_.assign(num_cells(), -1);
  std::vector<int> stack;
  int label = 0;
  for (int start = 0; start < num_cells(); ++start) {
    if (!passable_[start] || components_[start] >= 0) continue;
    components_[start] = label;
    stack.push_back(start);
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      const int cx = x(c), cy = y(c);
      const int nbrs[4][2] = {{cx + 1, cy}, {cx - 1, cy}, {cx, cy + 1}, {cx, cy - 1}};
      for (const auto& n : nbrs) {
        if (!passable(n[0], n[1])) continue;
        const int nc = cell(n[0], n[1]);
        if (components_[nc] >= 0) continue;
        components_[nc] = label;
        stack.push_back(nc);
      }
    }
    ++label;
  }
  return components_;
}

std::string read_file_text(const std::string& path) { return read_input_file(path); }

namespace {

constexpr int kMaxSide = 1 << 14;  // 16384: far beyond MovingAI's largest maps

int parse_header_number(const std::vector<std::string>& words, const std::string& file, int line) {
  const auto value = parse_int(words.size() == 2 ? words[1] : "");
  if (!value || *value <= 0 || *value > kMaxSide) {
    throw InputError(file, line, "expected '" + words[0] + " N' with 1 <= N <= " +
                                     std::to_string(kMaxSide) + ", got " + quote(words.size() > 1 ? words[1] : ""));
  }
  return *value;
}

bool is_map_char(char c) {
  return c == '.' || c == 'G' || c == 'S' || c == '@' || c == 'O' || c == 'T' || c == 'W';
}

}  // namespace

Grid parse_map(const std::string& text, const std::string& file) {
  const std::vector<std::string> lines = split_lines(text);
  int width = 0, height = 0;
  std::size_t row = 0;
  bool saw_type = false;
  for (; row < lines.size(); ++row) {
    const int line_no = static_cast<int>(row) + 1;
    const auto words = split_words(lines[row]);
    if (words.empty()) throw InputError(file, line_no, "empty line in the map header");
    if (words[0] == "type") {
      saw_type = true;
    } else if (words[0] == "height") {
      height = parse_header_number(words, file, line_no);
    } else if (words[0] == "width") {
      width = parse_header_number(words, file, line_no);
    } else if (words[0] == "map" && words.size() == 1) {
      break;
    } else {
      throw InputError(file, line_no,
                       "unexpected map header line (expected type, height, width or map)");
    }
  }
  if (row >= lines.size()) throw InputError(file, static_cast<int>(lines.size()), "no 'map' line");
  if (!saw_type) throw InputError(file, 1, "missing 'type' line");
  if (width == 0 || height == 0) throw InputError(file, static_cast<int>(row) + 1, "missing height or width");
  std::vector<std::uint8_t> passable(static_cast<std::size_t>(width) * height, 0);
  for (int y = 0; y < height; ++y) {
    const std::size_t index = row + 1 + y;
    const int line_no = static_cast<int>(index) + 1;
    if (index >= lines.size()) {
      throw InputError(file, line_no, "map ends after " + std::to_string(y) + " of " +
                                          std::to_string(height) + " rows");
    }
    const std::string& body = lines[index];
    if (static_cast<int>(body.size()) != width) {
      throw InputError(file, line_no, "row has " + std::to_string(body.size()) +
                                          " characters, expected " + std::to_string(width));
    }
    for (int x = 0; x < width; ++x) {
      const char c = body[x];
      if (!is_map_char(c)) {
        throw InputError(file, line_no, "invalid map character " + describe_char(c) +
                                            " at column " + std::to_string(x));
      }
      passable[static_cast<std::size_t>(y) * width + x] = (c == '.' || c == 'G' || c == 'S');
    }
  }
  for (std::size_t extra = row + 1 + height; extra < lines.size(); ++extra) {
    if (!lines[extra].empty()) {
      throw InputError(file, static_cast<int>(extra) + 1, "unexpected text after the last map row");
    }
  }
  return Grid(width, height, std::move(passable), file);
}

Grid load_map(const std::string& path) { return parse_map(read_file_text(path), path); }

double Grid::corridor_share() const {
  long long passable_cells = 0, corridor = 0;
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      if (!passable(x, y)) continue;
      ++passable_cells;
      const bool west = passable(x - 1, y), east = passable(x + 1, y);
      const bool north = passable(x, y - 1), south = passable(x, y + 1);
      if ((west && east && !north && !south) || (north && south && !west && !east)) ++corridor;
    }
  }
  return passable_cells == 0 ? 0.0 : static_cast<double>(corridor) / static_cast<double>(passable_cells);
}

}  // namespace mawpf
