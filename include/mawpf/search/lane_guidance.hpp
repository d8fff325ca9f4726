#pragma once
// Keep-right lanes in the two-lane aisles of a map: the guidance that capped
// distance tables put into their far field (DistanceTable::set_lanes), so
// that PIBT's candidates far from the goal follow one-way lanes and opposite
// flows do not meet head-on (docs/decisions.md, "Lane guidance"; graph
// guidance as in EPIBT, Yukhnevich and Andreychuk 2025).
//
// A two-lane strip is two parallel rows (or columns) of free cells bounded by
// blocked cells or the map border on both sides, at least kMinStripLength
// cells long. Keep right: eastbound traffic takes the lower row (south, y+1),
// westbound the upper one; northbound the east column, southbound the west
// one. A move along a strip in the other lane's direction is "against"; a
// move across it, into the other lane, is a lane change. Cells of wider
// areas, crossings and one-lane corridors have no lane.
#include <cstdint>
#include <vector>

#include "mawpf/model/motion_model.hpp"

namespace mawpf {

// What the guided cell distances add to a move of one cell (LaneGuidance):
// `against` for a move against a lane, `change` for a lane change. All zero:
// no guidance.
struct LaneCosts {
  int against = 0;
  int change = 0;
  bool any() const { return against > 0 || change > 0; }
  int max_move() const { return 1 + against + change; }  // the dearest move of one cell
};

class LaneGuidance {
 public:
  // Shorter strips are gaps between two obstacles, not aisles (a random map
  // has many of those).
  static constexpr int kMinStripLength = 4;

  explicit LaneGuidance(const MotionModel& model);

  // Bit d (directions E N W S, as MotionModel::passable_neighbours) is set
  // when a move in direction d out of the cell with passable index p drives
  // against the cell's lane.
  std::uint8_t against(std::size_t p) const { return moves_[p] & 0xF; }
  // Bit d set when a move in direction d out of that cell changes lanes.
  std::uint8_t changes(std::size_t p) const { return moves_[p] >> 4; }
  // Extra cost of the move in direction d out of the cell with passable index p.
  int extra(std::size_t p, int d, const LaneCosts& costs) const { return extra_of(moves_[p], d, costs); }
  // against(p) | changes(p) << 4: what extra() reads, for callers that
  // tabulate extra_of() over all 256 values (CellDistances).
  std::uint8_t moves(std::size_t p) const { return moves_[p]; }
  // The extra cost of a move in direction d out of a cell whose moves() are `bits`.
  static int extra_of(unsigned bits, int d, const LaneCosts& costs) {
    return ((bits >> d) & 1 ? costs.against : 0) + ((bits >> (4 + d)) & 1 ? costs.change : 0);
  }
  // Cells that have a lane (0: the map has no two-lane aisle).
  std::size_t lane_cells() const { return lane_cells_; }

 private:
  std::vector<std::uint8_t> moves_;  // per passable index: against() | changes() << 4
  std::size_t lane_cells_ = 0;
};

}  // namespace mawpf
