#pragma once
// Anytime refinement of a solution (MAPF-LNS, Li et al. IJCAI 2021, as in
// lacam3's refiner, with the MAWPF space-time A*): destroy the paths of a
// neighbourhood of agents, replan them one by one in a random order against
// everyone else's fixed paths (hard constraints, reservation table), keep the
// new paths when every agent found one and SoC did not grow by more than a
// small random allowance (LacamParams::refine_anneal), else restore; the best
// plan is kept aside while the current one is worse.
// The replanning A* is weighted (LacamParams::refine_weight): an improvement
// needs any path within the cost left, not a proof of optimality.
//
// Neighbourhoods, chosen by LNS2's adaptive weights: a random walk from the
// most delayed agent that was not a seed yet (a walk only through states from
// which the agent could still beat its current cost), the agents that cross
// its goal late (they set its hold time), agents sharing the intersections
// near its path, uniformly random agents, and the agents in the way of its
// cheaper path of fewest collisions (blockers.hpp; LacamParams::refine_blockers);
// it is replanned first.
// All randomness from one std::mt19937_64: same seed, same iterations.
#include <cstdint>
#include <string>
#include <vector>

#include "mawpf/model/instance.hpp"
#include "mawpf/search/distance_table.hpp"
#include "mawpf/search/reservation_table.hpp"
#include "mawpf/search/space_time_astar.hpp"
#include "mawpf/solvers/solver_params.hpp"
#include "mawpf/util/deadline.hpp"
#include "solvers/lacam/change_log.hpp"
#include "solvers/lns2/collision_graph.hpp"
#include "solvers/lns2/lns_neighborhood.hpp"

namespace mawpf::lacam {

class Refiner {
 public:
  // `tables` are the solver's distance tables (not owned; extended lazily);
  // `distances`, when not null, are c*_i (or lower bounds on them) known
  // already, so that no table is searched before an agent is replanned.
  Refiner(const Instance& instance, DistanceTables& tables, const LacamParams& params,
          std::uint64_t seed, const std::vector<int>* distances = nullptr);

  // Makes `plan` (a solution, Q_0..Q_k) the current one.
  void load(const std::vector<Config>& plan);
  // One destroy-and-replan iteration; true when the best SoC went down.
  bool step(const Deadline& deadline);
  // No agent is delayed: SoC equals the lower bound, nothing left to refine.
  bool optimal() const { return optimal_; }
  // The best SoC so far (the current plan may be worse: refine_anneal).
  long long soc() const { return best_soc_; }
  // The best solution as Q_0..Q_k (agents that arrived early wait at their goals).
  std::vector<Config> plan() const;
  // plan().size() without building it.
  std::size_t plan_steps() const;
  // Makes the best plan the current one and takes `other`'s paths (a solution
  // of the same instance, e.g. another refiner's) where they are cheaper and
  // fit among the current paths: one agent at a time, else together with one
  // other agent whose path differs there too (an improvement of two agents).
  // Returns the SoC gained.
  long long merge(const std::vector<Config>& other);

  // Shares the plan with another refiner through `log` (change_log.hpp), as
  // reader `reader`: step() first applies the changes the other one made,
  // and appends its own accepted change when it still fits after them.
  // (refiner_shared.cpp)
  void share(ChangeLog* log, int reader);
  // Seeds are agents with index % 2 == parity while one of them is delayed
  // (the other refiner takes the other half); -1: any agent.
  void set_seed_parity(int parity) { seed_parity_ = parity; }
  // Applies the other refiner's changes not applied yet (step() does first).
  void catch_up();
  // A cheaper plan from elsewhere (LaCAM*): load(), and with a log the other
  // refiner's plan too.
  void replace_plan(const std::vector<Config>& plan);
  // Accepted changes dropped as the other refiner's changes came first and
  // touched the same agents or left the new paths no room; changes applied
  // from the other refiner.
  long long lost_changes() const { return lost_changes_; }
  long long synced_changes() const { return synced_changes_; }

  long long iterations() const { return iterations_; }
  long long improvements() const { return improvements_; }
  long long worsenings() const { return worsenings_; }  // accepted, SoC grew
  long long unchanged() const { return unchanged_; }
  std::int64_t expansions() const { return expansions_; }
  // Expansions spent in iterations that were not accepted (failed or too costly).
  std::int64_t wasted_expansions() const { return wasted_expansions_; }
  // The neighbourhood kinds' weights, then the size levels' ("size2:0.700,...").
  std::string weights() const;
  // Per neighbourhood kind: iterations/improvements/SoC gained
  // ("randomwalk:812/60/95,..."); blockers also counts its fallbacks to a
  // random walk (no cheaper path within the cap, or too many in the way).
  std::string kind_stats() const;

 private:
  std::vector<int> neighborhood(NeighborhoodKind kind, const Deadline& deadline);
  int choose_size_level();
  double size_rate(std::size_t level) const;
  void update_size_weight(long long gain, std::int64_t expansions);
  int pick_delayed_agent();
  std::vector<int> late_crossers(int seed);
  static constexpr int kMaxGoalNeighborhood = 8;
  // pick_delayed_agent: a delay from which a capped seed is retried at once,
  // and the retries (4x the cap each: 4, 16, 64 times, up to refine_cap_growth).
  static constexpr int kHugeDelay = 1000;
  static constexpr int kCapGrowthSteps = 3;
  void commit(int agent, Path path);
  // Agent `agent`'s states Q_0..Q_cost of `plan`.
  static Path path_of(const std::vector<Config>& plan, int agent, int cost);
  bool try_paths(const std::vector<int>& agents, const std::vector<Path>& paths);
  bool publish(const std::vector<int>& agents, const std::vector<Path>& old_paths);
  void apply_change(const std::vector<int>& agents, const std::vector<Path>& paths);
  bool fits_instead(const std::vector<int>& agents, const std::vector<Path>& paths);
  void note_soc();  // the current plan is the best one when it is as cheap
  bool replan(const std::vector<int>& order, long long old_soc, const Deadline& deadline,
              long long& new_soc);
  long long allowed_increase();
  void keep_best(const std::vector<int>& agents, const std::vector<Path>& old_paths);
  void settle(NeighborhoodKind kind, const std::vector<int>& agents, std::vector<Path>& old_paths,
              bool accept, long long old_soc, long long new_soc, std::int64_t work);

  const Instance& instance_;
  DistanceTables& tables_;
  const int n_;
  const int base_size_;
  int size_;  // of the current iteration: base_size_ * 2^level
  int size_level_ = 0;
  // Per size level (refine_size_levels): decayed sums of SoC gained and of expansions.
  std::vector<double> size_gain_, size_work_;
  const std::int64_t max_expansions_;
  const int slack_;
  const double weight_;
  const bool wait_jumps_;
  const std::int64_t cap_growth_;
  const double anneal_;
  const bool repeat_seed_;
  const bool skip_unchanged_;
  const Path* seed_old_path_ = nullptr;  // during step(): the seed's path before it
  const int blockers_max_;
  // A blockers neighbourhood's cheaper path for the seed (blockers.hpp); empty otherwise.
  Path seed_new_path_;
  long long unchanged_ = 0;  // iterations ended early: the seed kept its path
  bool gained_ = false;      // the last iteration lowered the current SoC
  struct KindCounts {
    long long iterations = 0, improvements = 0, gained = 0;
  };
  std::vector<KindCounts> kind_counts_ =  // by NeighborhoodKind
      std::vector<KindCounts>(static_cast<std::size_t>(NeighborhoodKind::kBlockers) + 1);
  long long blockers_fallbacks_ = 0;

  ReservationTable table_;
  AStarWorkspace workspace_;  // the replanning searches' buffers, kept between them
  PathPool pool_;
  CollisionGraph graph_;  // empty: refinement keeps plans collision-free
  std::mt19937_64 rng_;
  AdaptiveSelector selector_;
  std::vector<int> distances_;  // c*_i
  std::vector<int> costs_;      // current cost of each agent
  std::vector<char> tabu_;      // agents already used as seeds since the last reset
  std::vector<int> capped_;     // per agent: its neighbourhoods that hit the cap in a row
  bool hit_cap_ = false;        // a search of the current iteration hit the cap
  int seed_ = -1;               // the delayed agent of the current neighbourhood
  long long soc_ = 0;           // the current plan's
  long long best_soc_ = 0;      // the best plan's: the current one when at_best_
  bool at_best_ = true;
  std::vector<Path> best_paths_;  // the best plan when !at_best_
  bool optimal_ = false;
  long long iterations_ = 0, improvements_ = 0, worsenings_ = 0;
  std::int64_t expansions_ = 0, wasted_expansions_ = 0;
  ChangeLog* log_ = nullptr;  // not owned; null: a plan of its own
  int reader_ = 0;
  int seed_parity_ = -1;
  long long lost_changes_ = 0, synced_changes_ = 0;
};

}  // namespace mawpf::lacam
