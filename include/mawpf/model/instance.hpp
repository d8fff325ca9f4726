#pragma once
// A MAWPF instance: map, model parameters, start and goal states (SPEC 5).
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "mawpf/model/grid.hpp"
#include "mawpf/model/motion_model.hpp"
#include "mawpf/model/state.hpp"

namespace mawpf {

struct Instance {
  std::shared_ptr<const Grid> grid;
  std::shared_ptr<const MotionModel> model;  // refers to *grid
  Config starts;
  Config goals;
  std::string map_file;  // as given on the command line
  std::string scen_file;

  int num_agents() const { return static_cast<int>(starts.size()); }
  const ModelParams& params() const { return model->params(); }
};

// Agents x states of the state graph: what a full set of exact distance
// tables holds, and the size that every "large instance" rule compares
// (TableParams::auto_work, refine_exact_work, LacamParams::portfolio_max_work).
inline std::size_t agent_states(const MotionModel& model, int agents) {
  return model.num_states() * static_cast<std::size_t>(agents);
}
inline std::size_t agent_states(const Instance& instance) {
  return agent_states(*instance.model, instance.num_agents());
}

// Builds an instance; the grid is shared, the model is built for `params`.
Instance make_instance(std::shared_ptr<const Grid> grid, ModelParams params, Config starts,
                       Config goals);

// Heading index <-> degrees (theta = h * 90 / Trot).
double heading_degrees(int heading, int trot);
// Returns -1 when `degrees` is not a multiple of 90/Trot in [0, 360).
int heading_from_degrees(double degrees, int trot);
// "90" when whole, else a short decimal ("22.5").
std::string format_degrees(int heading, int trot);
// "(x,y,theta,v)" as in result files.
std::string format_state(const AgentState& s, const Grid& grid, int trot);
// The same appended to `out` in place: result files hold hundreds of
// thousands of states (SPEC 7 counts writing them within the time limit).
void append_state(std::string& out, const AgentState& s, const Grid& grid, int trot);

}  // namespace mawpf
