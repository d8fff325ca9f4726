#pragma once
// LaCAM's endgame: when only a few agents are away from their goals and the
// search stagnates, solve the part of the map around them as an instance of
// its own and splice its plan in.
//
// Why: on random-64-64-20 at 400 agents LaCAM often has 395 of 400 agents at
// their goals within 2-4 s and then spends the rest of the time, and its
// restarts, on a pocket where one agent must pass through the goal cells of
// agents resting in a one-cell-wide passage: they have to back out, let it
// through and come back, a manoeuvre of tens of steps with turns on the spot.
// LaCAM over 400 agents adds its constraints one agent at a time to
// configurations of all 400 and finds it only by luck; prioritized planning
// cannot find it (the agents that must make way are planned before or after
// the one that needs the way, and either way one of them does not know).
// LaCAM or LNS2 over the dozen agents of the pocket alone finds it in
// milliseconds (each fails on some pockets where the other succeeds).
//
// The sub-instances: the region is the cells within a margin of the
// 4-connected routes of the agents away from their goals, and each of its
// connected parts is an instance of its own (cropped to its bounding box):
// every other cell is a wall, and every agent on a cell of the part is an
// agent of it. The others stay where they are, where no agent of the part
// can reach (a step's footprint lies on its straight segment, SPEC 4).
//
// The steps go into LaCAM's search as one more node below the node they
// start from (with the steps as its edge, as a macro step's), so that the
// plan of the goal is backtracked (and, with --anytime, LaCAM* goes on) as
// for any other goal node.
//
// It is deterministic for a seed: the sub-searches are bounded by PIBT calls
// and LNS2 iterations, not by time (the deadline only stops them early).
#include <cstdint>
#include <random>
#include <vector>

#include "mawpf/model/instance.hpp"
#include "mawpf/model/state.hpp"
#include "mawpf/solvers/solver.hpp"
#include "mawpf/util/deadline.hpp"

namespace mawpf::lacam {

struct EndgameStats {
  long long attempts = 0;    // sub-instances solved or tried
  long long sub_agents = 0;  // their agents, summed over the attempts
  long long pibt_calls = 0;  // LaCAM's PIBT calls on the sub-instances, all attempts
  long long iterations = 0;  // LNS2 iterations of the sub-instances, all attempts
  long long by_lacam = 0;    // parts solved by LaCAM (the others by LNS2)
  int solved_agents = 0;     // agents of the solved sub-instances, all attempts
  double ms = 0;             // time spent, all attempts
};

class Endgame {
 public:
  // `instance` is not owned and must outlive this object; `options` are the
  // run's (the sub-searches take its parameters, model and seed).
  Endgame(const Instance& instance, const SolveOptions& options);

  // Configurations Q_0 = q, ..., Q_T = the goals with every step
  // collision-free; empty when some part was not solved. `attempt`
  // (0, 1, ...) sets the margin: endgame_radius * 2^(attempt mod 3) cells.
  std::vector<Config> plan(const Config& q, int attempt, const Deadline& deadline);
  const EndgameStats& stats() const { return stats_; }

 private:
  std::vector<Config> plan_parts(const Config& q, int attempt, const Deadline& deadline);
  // Marks (region_ = 1) the cells within `margin` steps of the routes;
  // false when the deadline passed first.
  bool mark_region(const Config& q, int margin, const Deadline& deadline);
  std::vector<std::vector<int>> region_parts();
  struct Part {
    Instance instance;         // the part's box as an instance
    std::vector<int> members;  // its agents (indices of the whole instance)
    int x0 = 0, y0 = 0;        // the box's corner on the map
    bool away = false;         // some member is away from its goal
  };
  Part crop(const Config& q, const std::vector<int>& cells);
  Result solve_sub(const Instance& sub, const Deadline& deadline);
  bool solve_part(const Config& q, const std::vector<int>& part, std::vector<Config>& steps,
                  const Deadline& deadline);
  // Appends the cells of a shortest 4-connected route from `from` to `to`.
  void append_route(int from, int to, std::vector<int>& cells);

  const Instance* instance_;
  const SolveOptions* options_;
  std::mt19937_64 rng_;
  EndgameStats stats_;
  // BFS scratch per cell of the map (stamps and parents), reused.
  std::vector<std::uint32_t> seen_;
  std::vector<int> parent_;
  std::uint32_t stamp_ = 0;
  std::vector<std::uint8_t> region_;  // per cell: in the sub-instance
  std::vector<int> region_cells_;
};

}  // namespace mawpf::lacam
