#include "solvers/pibt/horizon_paths.hpp"

#include <algorithm>
#include <stdexcept>

namespace mawpf {

std::size_t CandidateSet::bytes() const {
  return sizeof(CandidateSet) + nodes.capacity() * sizeof(Node) + subtree_end.capacity() * sizeof(std::uint32_t) +
         leaf.capacity() * sizeof(std::uint32_t) + moves.capacity() +
         first_of.capacity() + firsts.capacity() * sizeof(AgentState) +
         last_of.capacity() * sizeof(std::uint32_t) + lasts.capacity() * sizeof(AgentState);
}

namespace {

// Grows `v` to `n` value-initialised elements in slices of 2^18, checking the
// deadline between slices: the first touch of a fresh page is what costs
// (over a second per 100 MB on a loaded virtual machine), so one big
// resize() is not interruptible. reserve() only maps address space.
template <class T>
bool grow_within(std::vector<T>& v, std::size_t n, const Deadline* deadline) {
  v.reserve(n);
  while (v.size() < n) {
    if (deadline && deadline->expired()) return false;
    v.resize(std::min(n, v.size() + (std::size_t{1} << 18)));
  }
  return true;
}

}  // namespace

HorizonPaths::HorizonPaths(const MotionModel& model, int horizon, bool prune,
                           std::size_t max_cache_bytes, const Deadline* deadline)
    : model_(&model), horizon_(horizon), prune_(prune), max_cache_bytes_(max_cache_bytes) {
  if (horizon < 1 || horizon > 32) throw std::invalid_argument("horizon must be in [1, 32]");
  if (!build_successor_graph(deadline)) return;  // ready_ stays false
  // Movement over L steps, then the stop path of the last state.
  reach_ = horizon * model.vmax() + model.vmax() * (model.vmax() + 1) / 2;
  shared_ = reach_ <= kMaxSharedReach;
  const std::size_t n = model.num_states();
  class_of_.assign(n / model.states_per_cell(), -1);
  ready_ = grow_within(slot_, n, deadline) && grow_within(stamp_, n, deadline);
}

int HorizonPaths::window_class(int cell) {
  const int p = model_->passable_index(cell);
  if (class_of_[p] >= 0) return class_of_[p];
  if (!shared_) return class_of_[p] = p;
  const Grid& grid = model_->grid();
  const int x0 = grid.x(cell), y0 = grid.y(cell);
  std::string bits;
  bits.reserve(static_cast<std::size_t>((2 * reach_ + 1) * (2 * reach_ + 1) / 8 + 1));
  unsigned char byte = 0;
  int used = 0;
  for (int y = y0 - reach_; y <= y0 + reach_; ++y) {
    for (int x = x0 - reach_; x <= x0 + reach_; ++x) {
      const bool free = x >= 0 && y >= 0 && x < grid.width() && y < grid.height() && grid.passable(grid.cell(x, y));
      byte = static_cast<unsigned char>(byte | (free ? 1 : 0) << used);
      if (++used == 8) {
        bits.push_back(static_cast<char>(byte));
        byte = 0;
        used = 0;
      }
    }
  }
  bits.push_back(static_cast<char>(byte));
  const auto [it, added] = classes_.try_emplace(std::move(bits), static_cast<int>(classes_.size()));
  return class_of_[p] = it->second;
}

bool HorizonPaths::build_successor_graph(const Deadline* deadline) {
  // Checked every 16,384 states (well under a millisecond); arrays grow as
  // they are filled, so page faults are spread between the checks.
  const auto expired = [&](std::uint32_t k) { return (k & 16383) == 0 && deadline && deadline->expired(); };
  const auto n = static_cast<std::uint32_t>(model_->num_states());
  state_of_.reserve(n);
  dead_.reserve(n);
  for (std::uint32_t k = 0; k < n; ++k) {
    if (expired(k)) return false;
    state_of_.push_back(model_->state_at(k));
    dead_.push_back(model_->stop_path_is_free(state_of_[k]) ? 0 : 1);
  }
  succ_begin_.reserve(std::size_t{n} + 1);
  // At most 6 successors per state (at rest: stay and two rotations, each with
  // or without accelerating); address space only, pages are touched as filled.
  succ_.reserve(std::size_t{n} * 6);
  for (std::uint32_t k = 0; k < n; ++k) {
    if (expired(k)) return false;
    succ_begin_.push_back(static_cast<std::uint32_t>(succ_.size()));
    if (dead_[k]) continue;  // nothing continues from a dead end
    model_->for_each_successor(state_of_[k], [&](const AgentState& next) {
      const std::uint32_t idx = model_->index(next);
      if (!dead_[idx]) succ_.push_back(idx);
    });
  }
  succ_begin_.push_back(static_cast<std::uint32_t>(succ_.size()));
  return true;
}

CandidateView HorizonPaths::get(const AgentState& start) {
  if (!model_->is_valid_state(start)) return CandidateView(empty_, *model_, 0);
  const int per_cell = model_->states_per_cell();
  const auto key = static_cast<std::uint32_t>(window_class(start.cell) * per_cell +
                                              static_cast<int>(model_->index(start) % per_cell));
  if (key >= cache_.size()) cache_.resize(std::max<std::size_t>(key + 1, 2 * cache_.size()));
  std::unique_ptr<CandidateSet>& slot = cache_[key];
  if (!slot) {
    ++enumerations_;
    slot = enumerate(start);
    cache_bytes_ += slot->bytes();
    cached_.push_back(key);
  }
  return CandidateView(*slot, *model_, start.cell);
}

// Oldest entries first, only down to the budget: dropping the whole cache at
// once made every ~80th step of a lifelong run (1,000 agents on the
// warehouse) cost 3-6 times a normal one (the frees, then every agent's
// candidates enumerated anew); this way each step evicts about what it added.
void HorizonPaths::trim() {
  while (cache_bytes_ > max_cache_bytes_ && !cached_.empty()) {
    std::unique_ptr<CandidateSet>& slot = cache_[cached_.front()];
    cached_.pop_front();
    cache_bytes_ -= slot->bytes();
    slot.reset();
  }
}

void HorizonPaths::stop_path(const AgentState& s, std::span<AgentState> out) const {
  AgentState cur = s;
  for (auto& state : out) {
    cur = model_->next_on_stop_path(cur);
    state = cur;
  }
}

std::unique_ptr<CandidateSet> HorizonPaths::enumerate(const AgentState& start) {
  CandidateSet& scratch = scratch_;
  scratch.horizon = horizon_;
  scratch.nodes.clear();
  scratch.leaf.clear();
  scratch.moves.clear();
  scratch.first_of.clear();
  scratch.firsts.clear();
  if (model_->is_valid_state(start)) {
    const std::uint32_t s = model_->index(start);
    for (const std::uint32_t first : successors(s)) {
      scratch.firsts.push_back(state_of_[first]);
      if (prune_) {
        best_paths(scratch, s, first);
      } else {
        const std::uint32_t node = add_node(scratch, first, CandidateSet::kRoot);
        dfs(scratch, first, node, 1, first != s ? 1 : 0);
      }
    }
  }
  to_preorder(scratch);
  index_distinct_lasts(scratch);
  // Cells relative to the start, so that starts with the same window share the set.
  for (auto& node : scratch.nodes) node.state.cell -= start.cell;
  for (auto& first : scratch.firsts) first.cell -= start.cell;
  for (auto& last : scratch.lasts) last.cell -= start.cell;
  // Copy into exactly sized vectors (the scratch ones grew geometrically).
  auto set = std::make_unique<CandidateSet>();
  set->horizon = horizon_;
  set->nodes.assign(scratch.nodes.begin(), scratch.nodes.end());
  set->subtree_end.assign(scratch.subtree_end.begin(), scratch.subtree_end.end());
  set->leaf.assign(scratch.leaf.begin(), scratch.leaf.end());
  set->moves.assign(scratch.moves.begin(), scratch.moves.end());
  set->first_of.assign(scratch.first_of.begin(), scratch.first_of.end());
  set->firsts.assign(scratch.firsts.begin(), scratch.firsts.end());
  set->last_of.assign(scratch.last_of.begin(), scratch.last_of.end());
  set->lasts.assign(scratch.lasts.begin(), scratch.lasts.end());
  return set;
}

// The dynamic program adds nodes layer by layer. Renumbered depth-first (the
// first states' trees in their order, children in the order they were
// added), every subtree is one range of ids, so any_free_candidate skips the
// nodes below a blocked step instead of visiting them: at 10,000 agents on
// warehouse-20-40-10-2-2 those were 85% of the nodes its scans visited.
// Candidate indices (leaf order) do not change, so neither does any ranking.
void HorizonPaths::to_preorder(CandidateSet& set) {
  const auto n = static_cast<std::uint32_t>(set.nodes.size());
  child_begin_.assign(std::size_t{n} + 1, 0);
  for (const auto& node : set.nodes) {
    if (node.parent != CandidateSet::kRoot) ++child_begin_[node.parent + 1];
  }
  for (std::uint32_t k = 0; k < n; ++k) child_begin_[k + 1] += child_begin_[k];
  children_.resize(n);
  renumber_.assign(child_begin_.begin(), child_begin_.end() - 1);  // fill cursor per parent
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t parent = set.nodes[k].parent;
    if (parent != CandidateSet::kRoot) children_[renumber_[parent]++] = k;
  }
  preorder_nodes_.resize(n);
  set.subtree_end.resize(n);
  std::uint32_t next = 0;
  for (std::uint32_t root = 0; root < n; ++root) {
    if (set.nodes[root].parent != CandidateSet::kRoot) continue;
    // Stack entries: old id << 1 | 1 once its children are pushed (then it closes).
    dfs_stack_.assign(1, root << 1);
    while (!dfs_stack_.empty()) {
      const std::uint32_t top = dfs_stack_.back();
      const std::uint32_t old = top >> 1;
      if (top & 1) {
        set.subtree_end[renumber_[old]] = next;
        dfs_stack_.pop_back();
        continue;
      }
      dfs_stack_.back() |= 1;
      renumber_[old] = next;
      const std::uint32_t parent = set.nodes[old].parent;
      preorder_nodes_[next++] = CandidateSet::Node{
          set.nodes[old].state, parent == CandidateSet::kRoot ? CandidateSet::kRoot : renumber_[parent]};
      for (std::uint32_t c = child_begin_[old + 1]; c-- > child_begin_[old];) dfs_stack_.push_back(children_[c] << 1);
    }
  }
  set.nodes.swap(preorder_nodes_);
  for (auto& leaf : set.leaf) leaf = renumber_[leaf];
}

// Before the cells become relative: the stamps are per absolute state index.
void HorizonPaths::index_distinct_lasts(CandidateSet& set) {
  next_stamp();
  set.last_of.resize(set.size());
  set.lasts.clear();
  for (std::size_t k = 0; k < set.size(); ++k) {
    const AgentState& last = set.nodes[set.leaf[k]].state;
    const std::uint32_t s = model_->index(last);
    if (stamp_[s] != layer_stamp_) {
      stamp_[s] = layer_stamp_;
      slot_[s] = static_cast<std::uint32_t>(set.lasts.size());
      set.lasts.push_back(last);
    }
    set.last_of[k] = slot_[s];
  }
}

void HorizonPaths::next_stamp() {
  if (++layer_stamp_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    layer_stamp_ = 1;
  }
}

std::uint32_t HorizonPaths::add_node(CandidateSet& set, std::uint32_t state, std::uint32_t parent) {
  set.nodes.push_back(CandidateSet::Node{state_of_[state], parent});
  return static_cast<std::uint32_t>(set.nodes.size() - 1);
}

void HorizonPaths::add_leaf(CandidateSet& set, std::uint32_t node, int moves) {
  set.leaf.push_back(node);
  set.moves.push_back(static_cast<std::uint8_t>(moves));
  set.first_of.push_back(static_cast<std::uint8_t>(set.firsts.size() - 1));
}

// Every sequence (no pruning): a trie of the enumerated paths.
void HorizonPaths::dfs(CandidateSet& set, std::uint32_t s, std::uint32_t parent, int depth, int moves) {
  if (depth == horizon_) {
    add_leaf(set, parent, moves);
    return;
  }
  for (const std::uint32_t next : successors(s)) {
    const std::uint32_t node = add_node(set, next, parent);
    dfs(set, next, node, depth + 1, moves + (next != s ? 1 : 0));
  }
}

// Layered dynamic program over the paths start -> first -> ...: the best
// (moves, arrival) node per state and depth; one candidate per last state.
void HorizonPaths::best_paths(CandidateSet& set, std::uint32_t start, std::uint32_t first) {
  const std::size_t base = set.nodes.size();
  labels_.clear();
  const auto changed = static_cast<std::uint8_t>(first != start ? 1 : 0);
  add_node(set, first, CandidateSet::kRoot);
  labels_.push_back(Label{first, changed, changed});
  std::size_t layer_begin = 0;
  for (int depth = 1; depth < horizon_; ++depth) {
    next_stamp();
    const std::size_t layer_end = labels_.size();
    for (std::size_t k = layer_begin; k < layer_end; ++k) {
      const Label cur = labels_[k];
      const auto parent = static_cast<std::uint32_t>(base + k);
      for (const std::uint32_t next : successors(cur.state)) {
        const bool step_changes = next != cur.state;
        const auto moves = static_cast<std::uint8_t>(cur.moves + (step_changes ? 1 : 0));
        const auto arrival = static_cast<std::uint8_t>(step_changes ? depth + 1 : cur.arrival);
        if (stamp_[next] == layer_stamp_) {
          Label& old = labels_[slot_[next]];
          if (moves < old.moves || (moves == old.moves && arrival < old.arrival)) {
            old.moves = moves;
            old.arrival = arrival;
            set.nodes[base + slot_[next]].parent = parent;
          }
          continue;
        }
        stamp_[next] = layer_stamp_;
        slot_[next] = static_cast<std::uint32_t>(labels_.size());
        add_node(set, next, parent);
        labels_.push_back(Label{next, moves, arrival});
      }
    }
    layer_begin = layer_end;
  }
  for (std::size_t k = layer_begin; k < labels_.size(); ++k) {
    add_leaf(set, static_cast<std::uint32_t>(base + k), labels_[k].moves);
  }
}

}  // namespace mawpf
