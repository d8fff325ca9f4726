#pragma once
// Timed trajectories for robots (docs/timed-trajectories.md): a plan's grid
// states as time-stamped poses and velocities in a metric, right-handed frame
// (ROS REP 103): x east, y north, origin at the map's bottom-left corner, yaw
// counter-clockwise from +x in radians, in (-pi, pi].
//
// One waypoint per configuration Q_k, at t = k * step_time, at the centre of
// the agent's cell ((col + 0.5, H - row - 0.5) * cell_size). v and omega are
// held over [t_k, t_k+1) (zero-order hold): v = the state's speed (cells it
// advances in the next step) * cell_size / step_time, omega = the heading
// change of the next step * (pi/2 / Trot) / step_time; both are the exact
// rates that take waypoint k to waypoint k+1 on the straight swept segment.
// The last waypoint has omega 0. Nothing is lost: plan_from_timed inverts it.
#include <string>
#include <vector>

#include "mawpf/io/result_io.hpp"
#include "mawpf/model/grid.hpp"

namespace mawpf {

struct TimedWaypoint {
  double t = 0, x = 0, y = 0, yaw = 0, v = 0, omega = 0;
};

using TimedTrajectory = std::vector<TimedWaypoint>;

struct TimedFrame {
  double cell_size = 1.0;  // metres per cell
  double step_time = 1.0;  // seconds per step
};

// Per agent, one waypoint per configuration of `plan`. Throws InputError
// naming `source` when the plan is empty, a state is out of the model, or
// cell_size / step_time is not positive and finite.
std::vector<TimedTrajectory> timed_trajectories(const std::vector<Config>& plan, const Grid& grid,
                                                const ModelParams& params, TimedFrame frame,
                                                const std::string& source);

// The inverse: the grid plan back from waypoints made by timed_trajectories
// (nearest cell, heading and speed). Throws InputError when a waypoint does
// not fall on a passable cell, a heading of the Trot grid or a speed in range.
std::vector<Config> plan_from_timed(const std::vector<TimedTrajectory>& agents, const Grid& grid,
                                    const ModelParams& params, TimedFrame frame);

// The exports of `mawpf export --format timed-json | timed-csv`.
std::string export_timed_json(const ResultFile& result, const Grid& grid, TimedFrame frame,
                              const std::string& source);
std::string export_timed_csv(const ResultFile& result, const Grid& grid, TimedFrame frame,
                             const std::string& source);

}  // namespace mawpf
