#include "mawpf/model/instance.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace mawpf {

Instance make_instance(std::shared_ptr<const Grid> grid, ModelParams params, Config starts,
                       Config goals) {
  Instance instance;
  instance.model = std::make_shared<const MotionModel>(*grid, params);
  instance.grid = std::move(grid);
  instance.starts = std::move(starts);
  instance.goals = std::move(goals);
  instance.map_file = instance.grid->name();
  return instance;
}

double heading_degrees(int heading, int trot) { return heading * 90.0 / trot; }

int heading_from_degrees(double degrees, int trot) {
  if (!(degrees >= 0.0 && degrees < 360.0)) return -1;
  const double exact = degrees * trot / 90.0;
  const long rounded = std::lround(exact);
  if (std::fabs(exact - static_cast<double>(rounded)) > 1e-4 * trot) return -1;
  if (rounded < 0 || rounded >= 4L * trot) return -1;
  return static_cast<int>(rounded);
}

std::string format_degrees(int heading, int trot) {
  if ((heading * 90) % trot == 0) return std::to_string(heading * 90 / trot);
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", heading_degrees(heading, trot));
  return buffer;
}

namespace {
void append_int(std::string& out, long long value) {
  char buffer[24];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  out.append(buffer, end);
}
}  // namespace

// Why in place: one string per field and per state took 22 ms for the
// 129,000 states of 400 agents on warehouse-20-40-10-2-2.
void append_state(std::string& out, const AgentState& s, const Grid& grid, int trot) {
  out += '(';
  append_int(out, grid.x(s.cell));
  out += ',';
  append_int(out, grid.y(s.cell));
  out += ',';
  out += format_degrees(s.heading, trot);  // short: no allocation
  out += ',';
  append_int(out, s.speed);
  out += ')';
}

std::string format_state(const AgentState& s, const Grid& grid, int trot) {
  std::string out;
  append_state(out, s, grid, trot);
  return out;
}

}  // namespace mawpf
