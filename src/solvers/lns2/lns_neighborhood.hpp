#pragma once
// Destroy heuristics of LNS2 (Li et al., AAAI 2022) for MAWPF, and the
// adaptive choice among them. Every neighbourhood is a set of distinct agents
// of at most `size` members, returned in increasing order; all randomness
// comes from the caller's std::mt19937_64 through `rng() % k`, so a seed gives
// the same neighbourhoods with every standard library.
#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "mawpf/model/motion_model.hpp"
#include "mawpf/solvers/solver_params.hpp"
#include "solvers/lns2/collision_graph.hpp"

namespace mawpf {

// kIntersection is used by LaCAM's anytime refinement (src/solvers/lacam/refiner.hpp).
enum class NeighborhoodKind : std::uint8_t {
  kCollision,
  kRandomWalk,
  kRandom,
  kIntersection,
  kGoal,
  kBlockers  // LaCAM's refinement: the agents in the way of the seed's cheaper path
};
std::string to_string(NeighborhoodKind kind);

// The heuristics that Lns2Params::neighborhood selects: all three for
// kAdaptive in the repair phase, else the named one.
std::vector<NeighborhoodKind> repair_kinds(Lns2Neighborhood choice);
// Refinement has no collisions to follow: kAdaptive and kCollision become
// the adaptive choice between random walk and random.
std::vector<NeighborhoodKind> refine_kinds(Lns2Neighborhood choice);

// The seed of a refinement neighbourhood: the agent with the largest delay
// (cost(i) - c*_i > 0) not marked in `tabu`, which it marks; once every
// delayed agent is marked, the marks are cleared and the search repeats.
// -1 when no agent is delayed. `tabu` has one entry per agent.
int pick_most_delayed(const std::function<int(int)>& delay, std::vector<char>& tabu);

// May a random walk of `agent` step into `next`, reaching it at time `t_next`?
using WalkFilter = std::function<bool(int agent, const AgentState& next, int t_next)>;

struct NeighborhoodContext {
  const MotionModel& model;
  const PathPool& pool;
  const CollisionGraph& graph;
  std::mt19937_64& rng;
  int size;  // the wanted neighbourhood size N
};

// One random walk in space-time from `agent`'s state at a random time of its
// path, along random successors that pass `filter`; returns an agent (other
// than `agent`, not in `exclude`) whose path collides with the walk's first
// blocked step, or -1 when the walk meets nobody before the pool's makespan.
int random_walk_hit(const NeighborhoodContext& ctx, int agent, const std::vector<int>& exclude,
                    const WalkFilter& filter);

// LNS2 collision-based: a random colliding agent's connected component of the
// collision graph; if it has at most N agents, all of them plus agents found
// by random walks; else N agents of a random walk on the component's edges.
// Empty when the graph has no edge.
std::vector<int> collision_neighborhood(const NeighborhoodContext& ctx, const WalkFilter& filter);
// `seed` plus agents met by random walks from the members' paths.
std::vector<int> random_walk_neighborhood(const NeighborhoodContext& ctx, int seed,
                                          const WalkFilter& filter);
// `seed` (if >= 0) plus agents drawn uniformly at random.
std::vector<int> random_neighborhood(const NeighborhoodContext& ctx, int seed);
// MAPF-LNS "intersection" (Li et al., IJCAI 2021): `seed` plus the agents whose
// paths sweep the intersection cells (three or more passable 4-neighbours)
// nearest to a random cell of `seed`'s path, found by breadth-first search over
// the grid from that cell, until N agents or the search ends.
std::vector<int> intersection_neighborhood(const NeighborhoodContext& ctx, int seed);


// Roulette-wheel choice among destroy heuristics with the LNS2 weight update:
// after an iteration of heuristic k that improved the objective by d > 0 with
// a neighbourhood of n agents, w_k <- r * d / n + (1 - r) * w_k; otherwise
// w_k <- (1 - decay) * w_k. All weights start at 1.
class AdaptiveSelector {
 public:
  explicit AdaptiveSelector(std::vector<NeighborhoodKind> kinds, double reaction = 0.01,
                            double decay = 0.01);
  NeighborhoodKind choose(std::mt19937_64& rng);
  // Each kind is chosen with probability at least `share` (0: by weight only),
  // so that no kind locks the others out after an early run of gains.
  void set_min_share(double share) { min_share_ = share; }
  // Updates the weight of the last choice.
  void update(double improvement, int neighborhood_size);
  const std::vector<NeighborhoodKind>& kinds() const { return kinds_; }
  const std::vector<double>& weights() const { return weights_; }
  // "collision:0.52,randomwalk:0.31,random:0.17" (normalised weights).
  std::string describe() const;

 private:
  std::vector<NeighborhoodKind> kinds_;
  std::vector<double> weights_;
  double reaction_, decay_;
  double min_share_ = 0.0;
  std::size_t last_ = 0;
};

// A uniform double in [0, 1) from 53 bits of the generator.
double uniform01(std::mt19937_64& rng);

}  // namespace mawpf
