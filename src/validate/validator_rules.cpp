// Single-agent rules of the validator (SPEC sections 2 and 3). These are
// written from the SPEC's words, not from MotionModel's primitive tables, so
// that a bug in the solvers' successor generation cannot hide here too. Only
// the swept-segment geometry and the map are shared with the model.
#include <cstdlib>

#include "mawpf/validate/validator.hpp"

namespace mawpf::validation {

namespace {

constexpr std::uint8_t kUnknown = 0xFF;  // parse_result's code for unreadable headings/speeds

// Unit vectors of the cardinal directions 0=E, 1=N, 2=W, 3=S (row 0 at the top).
constexpr int kDx[4] = {1, 0, -1, 0};
constexpr int kDy[4] = {0, -1, 0, 1};

std::string heading_text(int heading, int trot) {
  if (heading == kUnknown) return "?";
  if (heading >= 4 * trot) return "index " + std::to_string(heading);
  return format_degrees(heading, trot);
}

std::string degrees(int heading, int trot) { return heading_text(heading, trot) + " degrees"; }

Fault fault(std::string rule, std::string detail, int cell) {
  return Fault{std::move(rule), std::move(detail), cell};
}

// Movement part of a step: stay, forward or rotate (SPEC 3).
std::optional<Fault> check_movement(const MotionModel& model, const AgentState& from, const AgentState& to) {
  const Grid& grid = model.grid();
  const int trot = model.trot(), headings = model.num_headings();
  if (to.heading != from.heading) {
    // Forward and speed changes keep the heading, so this is a rotation.
    if (from.speed > 0) {
      return fault("rotate-while-moving",
                   "turns from " + degrees(from.heading, trot) + " to " + degrees(to.heading, trot) +
                       " at speed " + std::to_string(from.speed) + "; rotation needs speed 0",
                   from.cell);
    }
    const int turn = (to.heading - from.heading + headings) % headings;
    if (turn != 1 && turn != headings - 1) {
      return fault("illegal-move",
                   "heading jumps from " + degrees(from.heading, trot) + " to " + degrees(to.heading, trot) +
                       "; one rotation step turns by " + format_degrees(1, trot) + " degrees",
                   from.cell);
    }
    if (to.cell != from.cell) {
      return fault("illegal-move",
                   "rotates and moves to " + cell_text(to.cell, grid) + " in one step", from.cell);
    }
    return std::nullopt;
  }
  if (from.speed == 0) {
    if (to.cell == from.cell) return std::nullopt;  // stay (or forward by 0 cells)
    return fault("illegal-move",
                 "moves to " + cell_text(to.cell, grid) + " at speed 0; it must accelerate first",
                 from.cell);
  }
  if (to.cell == from.cell) {
    return fault("stay-while-moving",
                 "stays in place at speed " + std::to_string(from.speed) + "; it must advance " +
                     std::to_string(from.speed) + (from.speed == 1 ? " cell" : " cells"),
                 from.cell);
  }
  // Forward: exactly v cells along the (cardinal) heading. Compare in (x, y)
  // so that a move wrapping around a row end is never mistaken for legal.
  const int dir = model.params().direction(from.heading);
  const int ex = grid.x(from.cell) + from.speed * kDx[dir];
  const int ey = grid.y(from.cell) + from.speed * kDy[dir];
  if (grid.x(to.cell) != ex || grid.y(to.cell) != ey) {
    return fault("illegal-move",
                 "moves to " + cell_text(to.cell, grid) + ", but speed " + std::to_string(from.speed) +
                     " on heading " + degrees(from.heading, trot) + " leads to (" + std::to_string(ex) +
                     "," + std::to_string(ey) + ")",
                 from.cell);
  }
  return std::nullopt;
}

// Speed part of a step: keep, accelerate or decelerate, judged on the
// heading after the movement (SPEC 3).
std::optional<Fault> check_speed_change(const MotionModel& model, const AgentState& from, const AgentState& to) {
  const int change = static_cast<int>(to.speed) - static_cast<int>(from.speed);
  if (change == 0) return std::nullopt;
  const std::string speeds = "speed " + std::to_string(from.speed) + " -> " + std::to_string(to.speed);
  if (std::abs(change) > 1) {
    return fault("speed-change-too-large", speeds + "; one step changes speed by at most 1", to.cell);
  }
  if (!model.is_cardinal(to.heading)) {
    return fault(change > 0 ? "accelerate-non-cardinal" : "decelerate-non-cardinal",
                 speeds + " on heading " + degrees(to.heading, model.trot()) +
                     ", which is not cardinal",
                 to.cell);
  }
  return std::nullopt;
}

}  // namespace

std::string cell_text(int cell, const Grid& grid) {
  if (cell < 0 || cell >= grid.num_cells()) return "off-map";
  return "(" + std::to_string(grid.x(cell)) + "," + std::to_string(grid.y(cell)) + ")";
}

std::string state_text(const AgentState& s, const Grid& grid, int trot) {
  const std::string cell = s.cell < 0 || s.cell >= grid.num_cells()
                               ? std::string("off-map")
                               : std::to_string(grid.x(s.cell)) + "," + std::to_string(grid.y(s.cell));
  const std::string speed = s.speed == kUnknown ? std::string("?") : std::to_string(s.speed);
  return "(" + cell + "," + heading_text(s.heading, trot) + "," + speed + ")";
}

std::optional<Fault> check_state_range(const MotionModel& model, const AgentState& s) {
  const Grid& grid = model.grid();
  if (s.cell < 0 || s.cell >= grid.num_cells()) return fault("invalid-state", "cell is off the map", -1);
  if (!grid.passable(s.cell)) return fault("invalid-state", "cell is blocked", s.cell);
  if (s.heading == kUnknown) {
    return fault("invalid-state",
                 "heading is not a multiple of " + format_degrees(1, model.trot()) +
                     " degrees in [0, 360)",
                 s.cell);
  }
  if (s.heading >= model.num_headings()) {
    return fault("invalid-state",
                 "heading index " + std::to_string(s.heading) + " is not below 4*Trot = " +
                     std::to_string(model.num_headings()),
                 s.cell);
  }
  if (s.speed == kUnknown) return fault("invalid-state", "speed is negative or out of range", s.cell);
  if (s.speed > model.vmax()) {
    return fault("invalid-state",
                 "speed " + std::to_string(s.speed) + " exceeds Vmax = " + std::to_string(model.vmax()),
                 s.cell);
  }
  return std::nullopt;
}

std::optional<Fault> check_state(const MotionModel& model, const AgentState& s) {
  if (auto f = check_state_range(model, s)) return f;
  if (s.speed > 0 && !model.is_cardinal(s.heading)) {
    return fault("invalid-state",
                 "speed " + std::to_string(s.speed) + " on heading " + degrees(s.heading, model.trot()) +
                     "; only cardinal headings may move",
                 s.cell);
  }
  return std::nullopt;
}

std::optional<Fault> check_step(const MotionModel& model, const AgentState& from, const AgentState& to) {
  if (auto f = check_movement(model, from, to)) return f;
  return check_speed_change(model, from, to);
}

std::optional<Fault> check_swept_cells(const MotionModel& model, const AgentState& from,
                                       const AgentState& to) {
  int blocked = -1;
  model.for_each_swept_cell(from.cell, to.cell, [&](int c) {
    if (blocked < 0 && !model.grid().passable(c)) blocked = c;
  });
  if (blocked < 0) return std::nullopt;
  return fault("blocked-swept-cell",
               "moving from " + cell_text(from.cell, model.grid()) + " to " + cell_text(to.cell, model.grid()) +
                   " passes a blocked cell",
               blocked);
}

}  // namespace mawpf::validation
