#pragma once
#include <cstdint>
#include <vector>

#include "mawpf/model/motion_model.hpp"

namespace mawpf {

// A lower bound on the steps from a state to a goal state at rest, from the
// cell distance D of the state's cell (SPEC 3): the speed profile must cover
// at least D cells and end at v = 0 (speed changes by at most 1 per step),
// and the heading must pass through every cardinal direction the agent has to
// move in (east if the goal is east of it, ...) and end at the goal heading,
// one unit per resting step. A turn between two moving segments costs at
// least its rotation steps (the split of the speed profile costs one step,
// accelerating in the last rotation step saves one); only a first turn from
// rest may save a step. So the bound is admissible.
class KinematicBound {
 public:
  explicit KinematicBound(const MotionModel& model);
  // kUnreachable-free: `cell_distance` must be finite.
  int operator()(const AgentState& s, int cell_distance, const AgentState& goal) const;

 private:
  // Steps from speed v to cover at least d cells and stop: a dynamic program
  // up to cruise_from_ cells, one step per further Vmax cells beyond.
  int min_steps(int d, int v) const;
  int turns(int heading, int need, int goal_heading) const;  // from turns_
  // Least rotation units of a walk on the heading circle from heading h that
  // visits every cardinal direction of `mask` (bit d: direction d) and ends
  // at heading g, as a table [(h * 16 + mask) * headings + g].
  void build_turn_table();

  const MotionModel* model_;
  int cruise_from_ = 0;
  std::vector<int> steps_;  // [d * (Vmax + 1) + v]
  std::vector<std::uint8_t> turns_;
};

}  // namespace mawpf
