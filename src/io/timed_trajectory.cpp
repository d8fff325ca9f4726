// Timed trajectories: grid plan <-> (t, x, y, yaw, v, omega) waypoints.
#include "mawpf/io/timed_trajectory.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <nlohmann/json.hpp>

#include "mawpf/model/instance.hpp"
#include "mawpf/util/error.hpp"

namespace mawpf {

namespace {

constexpr double kPi = std::numbers::pi;

void check_frame(TimedFrame frame, const std::string& source) {
  if (!(frame.cell_size > 0) || !std::isfinite(frame.cell_size)) {
    throw InputError(source, 0, "cell size must be a positive number of metres");
  }
  if (!(frame.step_time > 0) || !std::isfinite(frame.step_time)) {
    throw InputError(source, 0, "step time must be a positive number of seconds");
  }
}

// Heading index -> yaw in (-pi, pi]: theta = h * 90 / Trot degrees is already
// counter-clockwise from east with north up (SPEC 2), as REP 103 wants.
double yaw_of(int heading, int trot) {
  const int half_turn = 2 * trot;  // headings per 180 degrees
  const int wrapped = heading > half_turn ? heading - 2 * half_turn : heading;
  return wrapped * (kPi / 2) / trot;
}

// Signed heading steps from h0 to h1 the short way round (a step rotates by 0 or +-1).
int heading_change(int h0, int h1, int num_headings) {
  int d = ((h1 - h0) % num_headings + num_headings) % num_headings;
  if (d > num_headings / 2) d -= num_headings;
  return d;
}

void check_state(const AgentState& s, const Grid& grid, const ModelParams& p, const std::string& source,
                 std::size_t t, std::size_t agent) {
  if (!grid.passable(s.cell) || s.heading >= p.num_headings() || s.speed > p.vmax) {
    throw InputError(source, 0, "step " + std::to_string(t) + ", agent " + std::to_string(agent) +
                                    ": state out of the model, no trajectory can be written");
  }
}

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  return buffer;
}

}  // namespace

std::vector<TimedTrajectory> timed_trajectories(const std::vector<Config>& plan, const Grid& grid,
                                                const ModelParams& params, TimedFrame frame,
                                                const std::string& source) {
  check_frame(frame, source);
  if (plan.empty()) throw InputError(source, 0, "the result has no plan to export");
  const std::size_t agents = plan.front().size();
  const double rate = frame.cell_size / frame.step_time;
  const double turn_rate = (kPi / 2) / params.trot / frame.step_time;
  std::vector<TimedTrajectory> out(agents, TimedTrajectory(plan.size()));
  for (std::size_t t = 0; t < plan.size(); ++t) {
    if (plan[t].size() != agents) throw InputError(source, 0, "configurations differ in length");
    for (std::size_t i = 0; i < agents; ++i) {
      const AgentState& s = plan[t][i];
      check_state(s, grid, params, source, t, i);
      TimedWaypoint& w = out[i][t];
      w.t = static_cast<double>(t) * frame.step_time;
      w.x = (grid.x(s.cell) + 0.5) * frame.cell_size;
      w.y = (grid.height() - grid.y(s.cell) - 0.5) * frame.cell_size;
      w.yaw = yaw_of(s.heading, params.trot);
      w.v = s.speed * rate;
      if (t + 1 < plan.size()) {
        w.omega = heading_change(s.heading, plan[t + 1][i].heading, params.num_headings()) * turn_rate;
      }
    }
  }
  return out;
}

std::vector<Config> plan_from_timed(const std::vector<TimedTrajectory>& agents, const Grid& grid,
                                    const ModelParams& params, TimedFrame frame) {
  check_frame(frame, "trajectory");
  std::vector<Config> plan;
  for (std::size_t i = 0; i < agents.size(); ++i) {
    if (i > 0 && agents[i].size() != agents[0].size()) {
      throw InputError("trajectory", 0, "agents have different numbers of waypoints");
    }
    for (std::size_t t = 0; t < agents[i].size(); ++t) {
      const TimedWaypoint& w = agents[i][t];
      const int x = static_cast<int>(std::floor(w.x / frame.cell_size));
      const int y = grid.height() - 1 - static_cast<int>(std::floor(w.y / frame.cell_size));
      const double steps = w.yaw / ((kPi / 2) / params.trot);
      const int h = ((static_cast<int>(std::lround(steps)) % params.num_headings()) + params.num_headings()) %
                    params.num_headings();
      const long speed = std::lround(w.v * frame.step_time / frame.cell_size);
      if (!grid.passable(x, y) || std::abs(steps - std::round(steps)) > 1e-6 || speed < 0 ||
          speed > params.vmax) {
        throw InputError("trajectory", 0, "agent " + std::to_string(i) + ", waypoint " + std::to_string(t) +
                                              " is not a state of the model");
      }
      if (plan.size() <= t) plan.resize(t + 1, Config(agents.size()));
      plan[t][i] = AgentState{grid.cell(x, y), static_cast<std::uint8_t>(h), static_cast<std::uint8_t>(speed)};
    }
  }
  return plan;
}

std::string export_timed_json(const ResultFile& result, const Grid& grid, TimedFrame frame,
                              const std::string& source) {
  using json = nlohmann::ordered_json;
  const auto trajectories = timed_trajectories(result.plan, grid, result.params, frame, source);
  json agents = json::array();
  for (std::size_t i = 0; i < trajectories.size(); ++i) {
    json waypoints = json::array();
    for (const TimedWaypoint& w : trajectories[i]) waypoints.push_back({w.t, w.x, w.y, w.yaw, w.v, w.omega});
    agents.push_back({{"id", i}, {"waypoints", std::move(waypoints)}});
  }
  const json doc = {
      {"format", "mawpf-timed-trajectory"},
      {"version", 1},
      {"frame",
       {{"convention", "REP 103: x east, y north, yaw counter-clockwise from +x in radians"},
        {"origin", "bottom-left corner of the map"},
        {"cell_size", frame.cell_size},
        {"step_time", frame.step_time},
        {"map_width", grid.width()},
        {"map_height", grid.height()}}},
      {"model", {{"vmax", result.params.vmax}, {"trot", result.params.trot},
                 {"follower", to_string(result.params.follower)}}},
      {"fields", {"t", "x", "y", "yaw", "v", "omega"}},
      {"agents", std::move(agents)}};
  return doc.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

std::string export_timed_csv(const ResultFile& result, const Grid& grid, TimedFrame frame,
                             const std::string& source) {
  const auto trajectories = timed_trajectories(result.plan, grid, result.params, frame, source);
  std::string out = "agent,t,x,y,yaw,v,omega\n";
  for (std::size_t i = 0; i < trajectories.size(); ++i) {
    for (const TimedWaypoint& w : trajectories[i]) {
      out += std::to_string(i) + "," + number(w.t) + "," + number(w.x) + "," + number(w.y) + "," +
             number(w.yaw) + "," + number(w.v) + "," + number(w.omega) + "\n";
    }
  }
  return out;
}

}  // namespace mawpf
