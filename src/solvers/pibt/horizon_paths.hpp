#pragma once
// Candidate horizon paths of PIBT for MAWPF (paper, Algorithm "PIBT for
// MAWPF", line getPaths): every admissible L-step state sequence from a start
// state, enumerated once per distinct start state by depth-first search over
// MotionModel::for_each_successor and cached.
//
// A candidate is kept only when its last state has a free stop path (else it
// is a dead end: no continuation exists). With pruning, among candidates with
// the same first and last state only one is kept: the one with the fewest
// moves, where a move is a step that changes the state (cell, heading or
// speed; i.e. every step but "stay at v = 0"); ties go to the earlier
// arrival (the last state change happens sooner), then to enumeration order.
// (moves, arrival) compose along a path, so the pruned set is computed by a
// layered dynamic program per first state instead of enumerating every
// sequence; without pruning every sequence is enumerated by DFS.
//
// The candidates depend only on the start's (heading, speed) and on which
// cells are passable within reach (L * Vmax cells of movement and the stop
// path beyond): starts whose windows of cells look the same share one set,
// stored with cells relative to the start cell. On warehouse-20-40-10-2-2
// the 38,756 passable cells have 2,761 distinct windows, so most of LaCAM's
// enumerations (92,000 at 1,000 agents) become cache hits.
#include <cstdint>
#include <deque>
#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "mawpf/model/motion_model.hpp"
#include "mawpf/solvers/solver_params.hpp"
#include "mawpf/util/deadline.hpp"
#include "mawpf/model/state.hpp"

namespace mawpf {

// The candidates of one start state as a tree of path nodes: each node holds
// a state and its parent node (kRoot for the first step); candidate k is the
// path from the first step to node leaf[k] (the L states after the start).
// The node ids of a candidate are read by walking the parents from its leaf
// (within one small array): a flat copy of them per candidate was 40% of a
// set's bytes, and fresh memory is what the candidate cache costs most on a
// random map (the kernel zeroing its pages: 30% of LaCAM's time at 200 agents
// on random-64-64-20, where every start state has a set of its own).
// Cells of the states are relative to the start cell (see CandidateView).
struct CandidateSet {
  static constexpr std::uint32_t kRoot = 0xFFFFFFFFu;
  struct Node {
    AgentState state;
    std::uint32_t parent;
  };
  int horizon = 0;
  // In depth-first preorder, each first state's tree after the one before:
  // a node's descendants are the nodes after it up to subtree_end (one past
  // the last), so a walk over the nodes skips a blocked step's subtree at once.
  std::vector<Node> nodes;
  std::vector<std::uint32_t> subtree_end;
  std::vector<std::uint32_t> leaf;        // node of the last state
  std::vector<std::uint8_t> moves;        // number of state-changing steps
  std::vector<std::uint8_t> first_of;     // index into `firsts`
  std::vector<AgentState> firsts;         // the distinct first states
  // Candidates share last states (one per first state each, with pruning):
  // the distinct ones, so that a ranking looks each distance up once.
  std::vector<std::uint32_t> last_of;     // index into `lasts`
  std::vector<AgentState> lasts;

  std::size_t size() const { return moves.size(); }
  const AgentState& first(std::size_t k) const { return firsts[first_of[k]]; }
  std::size_t bytes() const;
};

// A shared candidate set placed at a start cell: states with absolute cells.
class CandidateView {
 public:
  CandidateView(const CandidateSet& set, const MotionModel& model, int start_cell)
      : set_(&set), model_(&model), base_(start_cell) {}
  std::size_t size() const { return set_->size(); }
  std::size_t num_nodes() const { return set_->nodes.size(); }
  AgentState state(std::uint32_t node) const { return placed(set_->nodes[node].state); }
  // The node before `node` on its paths (CandidateSet::kRoot: a first step);
  // always a smaller id, so ids in increasing order visit parents first.
  std::uint32_t parent(std::uint32_t node) const { return set_->nodes[node].parent; }
  // One past the last node of `node`'s subtree (its descendants come right after it).
  std::uint32_t subtree_end(std::uint32_t node) const { return set_->subtree_end[node]; }
  std::uint32_t leaf(std::size_t k) const { return set_->leaf[k]; }
  AgentState first(std::size_t k) const { return placed(set_->first(k)); }
  int moves(std::size_t k) const { return set_->moves[k]; }
  // MotionModel::index of candidate k's last state.
  std::uint32_t last_index(std::size_t k) const { return model_->index(state(set_->leaf[k])); }
  // The distinct last states: candidate k ends in distinct_last(last_of(k)).
  std::size_t num_distinct_lasts() const { return set_->lasts.size(); }
  std::uint32_t distinct_last_index(std::size_t j) const { return model_->index(placed(set_->lasts[j])); }
  std::uint32_t last_of(std::size_t k) const { return set_->last_of[k]; }
  // Writes candidate k's L states to `out` (size L).
  void path(std::size_t k, std::span<AgentState> out) const { path_to(set_->leaf[k], out); }
  // Writes the states from the first step to `node` (at depth out.size() - 1) to `out`.
  void path_to(std::uint32_t node, std::span<AgentState> out) const {
    for (std::size_t t = out.size(); t-- > 0; node = set_->nodes[node].parent) out[t] = state(node);
  }

 private:
  AgentState placed(AgentState s) const {
    s.cell += base_;
    return s;
  }
  const CandidateSet* set_;
  const MotionModel* model_;
  int base_;
};

class HorizonPaths {
 public:
  // `model` is not owned and must outlive this object. trim() drops the
  // oldest entries of the cache while it holds more than `max_cache_bytes`.
  // With a `deadline` the construction (a pass over every state: seconds on
  // a 1000 x 1000 map) stops once it has passed, and ready() is then false.
  HorizonPaths(const MotionModel& model, int horizon, bool prune,
               std::size_t max_cache_bytes = kDefaultMaxCacheBytes, const Deadline* deadline = nullptr);
  static constexpr std::size_t kDefaultMaxCacheBytes = std::size_t{PibtParams{}.candidate_cache_mb} << 20;
  bool ready() const { return ready_; }

  int horizon() const { return horizon_; }
  // The candidates of `start` (cached). The view stays valid until trim().
  CandidateView get(const AgentState& start);
  // Drops the oldest entries while the cache exceeds its budget (FIFO); call
  // between generator calls.
  void trim();
  std::size_t cache_size() const { return cached_.size(); }
  int window_classes() const { return static_cast<int>(classes_.size()); }
  std::size_t cache_bytes() const { return cache_bytes_; }
  long long enumerations() const { return enumerations_; }  // cache misses so far

  // The stop path of `s` padded with stays to L states (written to `out`).
  void stop_path(const AgentState& s, std::span<AgentState> out) const;

  const MotionModel& model() const { return *model_; }
  // Successors of a state index that are not dead ends (precomputed CSR):
  // the steps every candidate is made of.
  std::span<const std::uint32_t> successors(std::uint32_t s) const {
    return {succ_.data() + succ_begin_[s], succ_begin_[s + 1] - succ_begin_[s]};
  }
  const AgentState& state_at(std::uint32_t s) const { return state_of_[s]; }

 private:
  bool build_successor_graph(const Deadline* deadline);  // false: stopped at the deadline
  // The class of a passable cell's window (cells within reach_), numbered in
  // order of first use; with sharing off, the passable index.
  int window_class(int cell);
  std::unique_ptr<CandidateSet> enumerate(const AgentState& start);
  void dfs(CandidateSet& set, std::uint32_t s, std::uint32_t parent, int depth, int moves);
  void best_paths(CandidateSet& set, std::uint32_t start, std::uint32_t first);
  std::uint32_t add_node(CandidateSet& set, std::uint32_t state, std::uint32_t parent);
  void add_leaf(CandidateSet& set, std::uint32_t node, int moves);
  void index_distinct_lasts(CandidateSet& set);
  void to_preorder(CandidateSet& set);  // renumbers the nodes depth-first, sets subtree_end
  void next_stamp();  // a fresh stamp for slot_/stamp_
  // Windows wider than this are not compared (long horizons, high speeds):
  // every cell is then its own class.
  static constexpr int kMaxSharedReach = 24;

  const MotionModel* model_;
  int horizon_;
  bool prune_;
  std::size_t max_cache_bytes_;
  std::size_t cache_bytes_ = 0;
  long long enumerations_ = 0;
  // Sets per (window class, local slot of (heading, speed)), grown as classes appear.
  std::vector<std::unique_ptr<CandidateSet>> cache_;
  std::deque<std::uint32_t> cached_;  // keys present in cache_, oldest first
  int reach_ = 0;                     // window radius in cells
  bool shared_ = false;               // windows small enough to compare
  std::vector<std::int32_t> class_of_;  // per passable index, -1 = not seen yet
  std::unordered_map<std::string, int> classes_;  // window bits -> class
  CandidateSet empty_;                                 // for states outside the model
  std::vector<std::uint8_t> dead_;          // per state index: no free stop path
  std::vector<AgentState> state_of_;       // state index -> state
  std::vector<std::uint32_t> succ_begin_;  // CSR of live successors
  std::vector<std::uint32_t> succ_;
  bool ready_ = false;

  // Enumeration scratch (reused between calls): per node of the dynamic
  // program its state index, moves and arrival (step of the last change).
  struct Label {
    std::uint32_t state;
    std::uint8_t moves;
    std::uint8_t arrival;
  };
  std::vector<Label> labels_;
  CandidateSet scratch_;
  std::vector<std::uint32_t> child_begin_, children_, renumber_, dfs_stack_;  // to_preorder scratch
  std::vector<CandidateSet::Node> preorder_nodes_;
  std::vector<std::uint32_t> slot_;   // state index -> label in the layer being built
  std::vector<std::uint32_t> stamp_;  // state index -> layer stamp of slot_
  std::uint32_t layer_stamp_ = 0;
};

}  // namespace mawpf
