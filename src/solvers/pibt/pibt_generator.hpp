#pragma once
// PIBT for MAWPF (paper, Algorithm "PIBT for MAWPF"): a configuration
// generator that gives every agent an L-step horizon path, and the
// rolling-horizon `pibt` solver built on it.
//
// Generator semantics (decisions where the paper is open):
//  - Candidates: HorizonPaths (all admissible L-step sequences, dead ends and
//    unreachable last states dropped, optional pruning). Order: distance of
//    the last state to the goal, then fewer moves, then a random tie-break
//    from the generator's seeded rng.
//  - Division sort: the ranking of an agent's candidates from its current
//    state is kept per agent (one entry: the state it was last planned from)
//    and is sorted lazily K at a time (nth_element + sort of the next K),
//    only as far as some call has needed it. Ties of (distance, moves) are
//    shuffled again on every call when first reached. Without division sort
//    every call ranks all candidates with one full sort.
//  - Default path of an agent = its stop path padded with stays (the analogue
//    of "stay"); for an agent constrained to a first state c (LaCAM) it is c
//    followed by the stop path of c. A failing agent falls back to it.
//  - Priority inheritance: after agent i reserves a candidate, every unplanned
//    agent whose default path collides with the reservations (SPEC 4, per step
//    over the L steps) is planned recursively; if one fails, everything that
//    subtree reserved is undone and i tries its next candidate. Each
//    top-level call may spend at most 1000 nested calls (then inheritance
//    in that subtree fails), which bounds the worst case of the undo search.
//    With PibtParams::push_limit, a nested call does not take a candidate
//    that pushes more than that (agents to move, counted per step and cell).
//    The agents at rest that a candidate runs over give a lower bound of
//    that count without reserving it: a candidate over the limit by that
//    bound is rejected at once, and the free pass looks for a free candidate
//    within it (same decisions as reserving and counting, fewer steps).
//  - A call that has rejected PibtParams::free_pass_after candidates checks
//    in one pass over its candidate tree whether any candidate is free at
//    all, and fails at once when none is (same outcome, far fewer tries).
//  - An unconstrained agent at rest on its goal whose stay is free is
//    reserved staying without a call: the call would choose exactly that.
//  - Collisions are checked against planned agents only, and every reserved
//    path was checked against all reservations before it, so the output is
//    collision-free among all agents. The default path is itself a candidate,
//    so a top-level call can fail only when two default paths collide, a
//    constraint is unsatisfiable, or (with a push limit) a nested call cannot
//    clear the top-level agent's default path; generate() then reports failure.
//  - Variant classic: the same procedure with L = 1 (one-step successors,
//    fallback = first step of the stop path).
#include <algorithm>
#include <cstdint>
#include <memory>
#include <numeric>
#include <random>
#include <span>
#include <vector>

#include "mawpf/util/zeroed_array.hpp"
#include "mawpf/search/distance_table.hpp"
#include "solvers/pibt/best_first_candidates.hpp"
#include "solvers/pibt/horizon_paths.hpp"
#include "solvers/pibt/horizon_reservation.hpp"
#include "mawpf/solvers/pibt.hpp"

namespace mawpf::pibt {

struct Constraint {
  int agent;
  AgentState first;  // the agent's state in Q_1
};

struct GeneratorStats {
  long long calls = 0;        // generate() calls
  long long failures = 0;     // generate() calls that returned false
  long long pibt_calls = 0;   // recursive PIBT(i) calls
  long long best_first_calls = 0;      // calls that took candidates from BestFirstCandidates
  long long best_first_nodes = 0;      // nodes their searches pushed
  long long top_level_calls = 0;      // plan() calls of generate() itself
  long long best_first_switched_at = -1;  // generate() call after which best-first was off (-1: never)
};

class Generator {
 public:
  // `instance` and `dist` are not owned and must outlive the generator.
  // With a `deadline`, building the candidate-path graph stops once it has passed; ready() then is false.
  Generator(const Instance& instance, DistanceTables& dist, const PibtParams& params, std::uint64_t seed,
            const Deadline* deadline = nullptr);
  bool ready() const { return paths_.ready(); }

  int horizon() const { return horizon_; }
  // Plans Q_1..Q_L from `from` (written to out[0..L-1]), agents in `order`
  // (decreasing priority). False when it failed (constraint unsatisfiable,
  // colliding fallbacks, or the deadline passed); `out` is then meaningless.
  bool generate(const Config& from, std::span<const int> order, std::span<const Constraint> constraints,
                std::vector<Config>& out, const Deadline& deadline);
  // True when the single step from -> to is collision-free (SPEC 4).
  bool step_is_free(const Config& from, const Config& to);
  const GeneratorStats& stats() const { return stats_; }
  long long candidate_enumerations() const { return paths_.enumerations(); }
  // Drops agent i's cached candidate ranking: needed when its distance table
  // changes while its state does not (lifelong: a new task).
  void forget_ranking(int i) { rankings_[i] = Ranking{}; }

 private:
  std::span<AgentState> chosen(int i) { return {chosen_.data() + i * horizon_, static_cast<std::size_t>(horizon_)}; }
  std::span<const AgentState> fallback(int i) const {
    return {default_.data() + i * horizon_, static_cast<std::size_t>(horizon_)};
  }
  void setup(const Config& from, std::span<const Constraint> constraints);
  void build_touch_index();
  void teardown(std::span<const Constraint> constraints);
  bool plan(int i);
  bool stays_at_goal(int i);
  bool uses_best_first(int i);
  void update_best_first_switch();
  bool plan_from_set(int i);  // candidates of the cached full set
  bool plan_best_first(int i);
  struct BestFirstCall;
  bool try_best_first_groups(int i, BestFirstCall& call);
  bool try_best_first(int i, const BestFirstCandidates& search, std::uint32_t leaf);
  bool plan_full_sort(int i, const CandidateView& cands, std::size_t memo);
  bool plan_division_sort(int i, const CandidateView& cands, std::size_t memo);
  bool try_candidate(int i, const CandidateView& cands, std::uint64_t key, std::size_t memo);
  bool path_is_free(int i, const CandidateView& cands, std::size_t k, std::size_t memo);
  bool any_free_candidate(int i, const CandidateView& cands, std::size_t memo);
  bool commit(int i);
  bool inherit(int i);
  template <class Visit>
  bool for_each_blocked(int i, Visit&& visit);
  bool pushes_too_much(int i);
  // The push limit applies to the active call (a nested one).
  bool limits_pushes() const { return params_.push_limit > 0 && depth_ > 1; }
  // A lower bound of the weight pushes_too_much() gives `path` of agent i,
  // without reserving it: the unplanned agents at rest on its swept cells
  // (their default path stays there, so every such sweep blocks it), counted
  // as there; stops counting past the limit.
  int resting_pushes(int i, std::span<const AgentState> path) const;
  // Appends the sort key of every candidate that can reach the goal: one
  // distance lookup per distinct last state.
  void rank_candidates(DistanceTable& table, const CandidateView& cands, std::uint64_t salt,
                       std::vector<std::uint64_t>& keys);

  // Division sort state of one agent: keys of its candidates from `start`,
  // sorted in [0, sorted) and not smaller than that prefix beyond it.
  struct Ranking {
    std::uint32_t start = 0xFFFFFFFFu;
    std::vector<std::uint64_t> keys;
    std::size_t sorted = 0;
  };
  void refresh_ranking(int i, const CandidateView& cands);
  void extend_ranking(Ranking& r) const;

  const Instance* instance_;
  const MotionModel* model_;
  DistanceTables* dist_;
  PibtParams params_;
  int horizon_;
  int n_;
  std::mt19937_64 rng_;
  HorizonPaths paths_;
  HorizonReservation reservation_;
  GeneratorStats stats_;

  // Per-call state (sized once, reset per call).
  const Config* from_ = nullptr;
  const Deadline* deadline_ = nullptr;
  bool aborted_ = false;
  long long subtree_budget_ = 0;  // nested calls left below the current top-level call
  std::vector<std::uint8_t> planned_;
  int depth_ = 0;                       // active plan() calls (1: a top-level call)
  std::vector<std::int32_t> planned_stack_;
  std::vector<AgentState> chosen_;   // [i*L + t]
  std::vector<std::uint32_t> chain_ids_;  // path_is_free: the L node ids of a candidate
  std::vector<AgentState> default_;  // [i*L + t]
  std::vector<AgentState> fixed_;
  std::vector<std::uint8_t> has_fixed_;
  std::vector<std::uint64_t> keys_;  // full sort: stack of keys of the active calls
  std::vector<Ranking> rankings_;    // division sort: per agent
  std::vector<std::uint16_t> last_distance_;  // rank_candidates: per distinct last state
  // Per depth of nested best-first calls: the search and its current group
  // (objects stay put while deeper calls add more).
  struct BestFirstCall {
    BestFirstCall(const HorizonPaths& paths, int horizon) : search(paths, horizon) {}
    BestFirstCandidates search;
    std::vector<std::uint32_t> group;
  };
  std::vector<std::unique_ptr<BestFirstCall>> best_first_calls_;
  bool best_first_off_ = false;  // switched to the full set (update_best_first_switch)
  // Per active call, the collision status of each candidate-tree node (0
  // unknown, 1 free, 2 its step collides, 3 an earlier step does): the
  // reservations are the same for every candidate of one call, since a
  // failed candidate undoes its subtree. A node marked 1 has a free path
  // from the start (it is only checked after its parent was found free).
  std::vector<std::uint8_t> memo_;
  std::vector<int> node_depth_;  // any_free_candidate: per node
  // Cell -> unplanned agents whose default path touches it (CSR over pairs):
  // first index into touch_pairs_ + 1, 0 = none (zero pages until used).
  ZeroedArray<std::int32_t> touch_head_;
  std::vector<std::pair<std::int32_t, std::int32_t>> touch_pairs_;  // (cell, agent)
  // Cell -> agent + 1 of the unconstrained agent at rest there (0 = none).
  ZeroedArray<std::int32_t> resting_at_;
};

// Dynamic priorities as in PIBT/LaCAM: start at a fractional tie-breaker
// (distance to goal, scaled into [0, 1)), +1 per step away from the goal,
// back to the fraction at the goal.
std::vector<float> initial_priorities(const Instance& instance, DistanceTables& dist);
void update_priorities(const Config& q, const Config& goals, std::vector<float>& priorities);
// Agents by decreasing priority (ties: lower index first); float (LaCAM,
// PIBT) or double (lifelong) priorities.
template <class Priority>
std::vector<int> priority_order(const std::vector<Priority>& priorities) {
  std::vector<int> order(priorities.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return priorities[a] > priorities[b]; });
  return order;
}

// The states LaCAM's constraint trees may fix an agent to from `s`: its
// successors that can still brake (no dead end) and from which `table`
// reaches the goal.
template <class F>
void for_each_live_successor(const MotionModel& model, DistanceTable& table, const AgentState& s, F&& f) {
  model.for_each_successor(s, [&](const AgentState& next) {
    if (next.speed > 0 && !model.stop_path_is_free(next)) return;
    if (table.get(next) == DistanceTable::kUnreachable) return;
    f(next);
  });
}

// The rolling-horizon PIBT solver: generate L configurations, commit Q_1.

}  // namespace mawpf::pibt
