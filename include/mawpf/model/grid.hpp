#pragma once
// A MovingAI grid map. Cell (x, y): x is the column, y the row (0 = top line),
// vertex id y*width+x. Passable: '.', 'G', 'S'; everything else is blocked.
#include <cstdint>
#include <string>
#include <vector>

namespace mawpf {

class Grid {
 public:
  Grid() = default;
  Grid(int width, int height, std::vector<std::uint8_t> passable, std::string name = "");

  int width() const { return width_; }
  int height() const { return height_; }
  int num_cells() const { return width_ * height_; }
  int x(int cell) const { return cell % width_; }
  int y(int cell) const { return cell / width_; }
  int cell(int x, int y) const { return y * width_ + x; }
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  bool passable(int cell) const { return cell >= 0 && cell < num_cells() && passable_[cell] != 0; }
  bool passable(int x, int y) const { return inside(x, y) && passable_[cell(x, y)] != 0; }
  int num_passable() const;
  // File name as given (used in result files and error messages).
  const std::string& name() const { return name_; }

  // Share of the passable cells that are one-cell corridors: passable only
  // ahead and behind (west and east, or north and south). About 0.43 on the
  // width-one warehouses, at most 0.13 on the other benchmark maps.
  double corridor_share() const;
  // 4-connected component label per cell (-1 for blocked), computed on demand.
  const std::vector<int>& components() const;

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint8_t> passable_;
  std::string name_;
  mutable std::vector<int> components_;
};

// Parses MovingAI map text; `file` names the source in errors. Throws InputError.
Grid parse_map(const std::string& text, const std::string& file);
// Reads a map file. Throws InputError (unreadable file, malformed header or rows).
Grid load_map(const std::string& path);
// Reads a whole file into a string; throws InputError when it cannot be read,
// is not a regular file or exceeds the default input bound (read_input_file).
std::string read_file_text(const std::string& path);

}  // namespace mawpf
