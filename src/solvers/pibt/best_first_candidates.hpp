#pragma once
// PIBT's free candidates of one call in ranking order, generated lazily from
// the agent's exact distance table instead of enumerated in full, ranked and
// then checked against the reservations one by one.
//
// PIBT ranks an agent's candidate paths by (distance of the last state to
// the goal, moves) and takes the first one that is free and whose pushes
// succeed, usually among the first few. A best-first search over (first,
// depth, state) nodes, keyed
//   p(node) = d(state) - (L - depth), the least distance a last state below
//   the node can have (one step lowers an exact distance by at most 1),
// then moves, then arrival (the depth of the last state change), gives them
// group by group in that order. Every step raises (p, moves): a step that
// changes the state adds a move, a stay adds 1 to p (same state, one step
// fewer left). So a node is settled with its least (moves, arrival) when
// first popped, as in Dijkstra's algorithm, and leaves (depth L, where p is
// the last state's distance) come out in ranking order. Steps that collide
// with the call's reservations are not taken (the reservations do not change
// during a call: a failed candidate undoes what it reserved), so every leaf
// is a free candidate, and per (first, last) pair the search finds the free
// path with the fewest moves, then the earliest arrival (the full set's
// pruning keeps one path per pair, free or not). An exhausted search means
// no free candidate is left. Only exact tables qualify: a capped table's
// estimate can drop by more than 1 per step.
#include <cstdint>
#include <span>
#include <vector>

#include "mawpf/model/motion_model.hpp"
#include "mawpf/search/distance_table.hpp"
#include "solvers/pibt/horizon_paths.hpp"
#include "solvers/pibt/horizon_reservation.hpp"

namespace mawpf::pibt {

class BestFirstCandidates {
 public:
  // `paths` (its successor graph) must outlive this object.
  BestFirstCandidates(const HorizonPaths& paths, int horizon) : paths_(&paths), horizon_(horizon) {}

  // Starts the candidates from `start` towards the goal of `table` (exact)
  // that are free of `reservation` (not owned; unchanged until the next
  // begin()); with `fixed_first`, only those whose first state is *fixed_first.
  void begin(const AgentState& start, DistanceTable& table, const HorizonReservation& reservation,
             const AgentState* fixed_first);
  // Fills `group` with the leaves of every free candidate of the least
  // (distance, moves) not given yet, in the search's order; false when none is left.
  bool next_group(std::vector<std::uint32_t>& group);
  // Candidate `leaf`'s L states after the start.
  void path(std::uint32_t leaf, std::span<AgentState> out) const;
  std::size_t nodes() const { return nodes_.size(); }  // labels this search pushed

 private:
  struct Node {
    std::uint32_t state;
    std::uint32_t parent;  // kNone for a first step
    std::uint32_t root;    // the node of its first step
    std::uint8_t depth;    // 1 = the first step, L = a leaf
    std::uint8_t moves;
    std::uint8_t arrival;  // depth of the last state change (0: none)
    std::uint8_t status;   // kOpen, kSettled (popped) or kSuperseded (a better label came)
  };
  static constexpr std::uint8_t kOpen = 0, kSettled = 1, kSuperseded = 2;
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  // Pushes a label of (root, depth, state), reached from `from` (the parent's
  // state), unless a settled or no worse one exists or the step collides.
  void relax(const AgentState& from, std::uint32_t state, std::uint32_t parent, std::uint32_t root,
             int depth, int moves, int arrival);
  void expand(std::uint32_t id);
  std::uint32_t& best_of(std::uint64_t key);  // open addressing; kNone when new
  static std::uint64_t node_key(std::uint32_t root, int depth, std::uint32_t state) {
    return (std::uint64_t{state} << 24) | (std::uint64_t{root} << 8) |
           static_cast<std::uint64_t>(depth);
  }

  const HorizonPaths* paths_;
  int horizon_;
  DistanceTable* table_ = nullptr;
  const HorizonReservation* reservation_ = nullptr;
  std::vector<Node> nodes_;
  // Min-heap of (p, moves, arrival, push order | node id): the push order
  // makes equal keys pop first-in first-out whatever the heap does.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> heap_;
  std::uint32_t sequence_ = 0;
  std::vector<std::uint64_t> slot_keys_;  // open addressing: node key per slot
  std::vector<std::uint32_t> slot_best_;  // its best label's node
  std::vector<std::uint32_t> slot_stamp_;
  std::uint32_t stamp_ = 0;
  std::size_t used_ = 0;
};

}  // namespace mawpf::pibt
