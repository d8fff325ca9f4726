#include "mawpf/search/space_time_astar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "mawpf/util/zeroed_array.hpp"
#include "search/flat_hash_map.hpp"

namespace mawpf {
namespace {

struct Node {
  AgentState state;
  std::int32_t t;
  std::int32_t parent;  // index into the node vector, -1 for the root
};

struct OpenEntry {
  std::int32_t f;
  std::int32_t h;
  std::int32_t g;
  std::int32_t node;
};

// Pops the smallest f; among equal f the node nearer the goal (smaller h), then
// the deeper one (larger g), then the newer one, so that the order is
// deterministic. Where g + h >= hold time, smaller h at equal f is larger g;
// where the goal's hold time dominates f (another agent crosses the goal
// late), the h tie-break heads for the goal and waits near it instead of
// expanding the whole space-time volume up to the hold time.
struct OpenOrder {
  bool operator()(const OpenEntry& a, const OpenEntry& b) const {
    if (a.f != b.f) return a.f > b.f;
    if (a.h != b.h) return a.h > b.h;
    if (a.g != b.g) return a.g < b.g;
    return a.node < b.node;
  }
};

// The open list: one binary heap by OpenOrder, or, when every priority lies
// in [0, max_priority] with max_priority < kMaxBuckets (weighted searches with
// a cost bound: LaCAM --anytime's refinement), one small heap per priority
// value. Same pop order (OpenOrder is a total order); why: the one big heap's
// sift-down was about 20% of the refinement's time (perf, empty-32-32).
class OpenList {
 public:
  static constexpr int kMaxBuckets = 1 << 16;
  // Empties the list; max_priority < 0 or >= kMaxBuckets: one heap.
  void start(int max_priority) {
    heap_.clear();
    for (int b : touched_) buckets_[b].clear();
    touched_.clear();
    size_ = 0;
    bucketed_ = max_priority >= 0 && max_priority < kMaxBuckets;
    if (bucketed_ && static_cast<int>(buckets_.size()) <= max_priority) buckets_.resize(max_priority + 1);
    min_ = bucketed_ ? max_priority : 0;
  }
  bool empty() const { return size_ == 0; }
  void push(const OpenEntry& e) {
    ++size_;
    if (!bucketed_) {
      heap_.push_back(e);
      std::push_heap(heap_.begin(), heap_.end(), OpenOrder{});
      return;
    }
    std::vector<OpenEntry>& b = buckets_[e.f];
    if (b.empty()) touched_.push_back(e.f);
    b.push_back(e);
    std::push_heap(b.begin(), b.end(), OpenOrder{});
    min_ = std::min(min_, static_cast<int>(e.f));
  }
  // The least entry; the list must not be empty.
  const OpenEntry& top() {
    if (!bucketed_) return heap_.front();
    while (buckets_[min_].empty()) ++min_;
    return buckets_[min_].front();
  }
  void pop() {
    --size_;
    if (bucketed_) top();  // moves min_ to the least non-empty bucket
    std::vector<OpenEntry>& h = bucketed_ ? buckets_[min_] : heap_;
    std::pop_heap(h.begin(), h.end(), OpenOrder{});
    h.pop_back();
  }

 private:
  std::vector<OpenEntry> heap_;
  std::vector<std::vector<OpenEntry>> buckets_;
  std::vector<int> touched_;  // buckets that got an entry since start()
  bool bucketed_ = false;
  int min_ = 0;  // no entry in a bucket below
  std::size_t size_ = 0;
};

// Best g seen for a (state, capped t) key, and whether it was expanded; four
// bytes, so that a dense entry is eight (the dense set's cache misses were
// the search's largest cost).
struct Seen {
  std::int32_t g : 31;
  std::int32_t closed : 1;  // 0 or -1 (a one-bit signed field): test as a bool
};

struct DenseSeen {  // all zero = never seen (a ZeroedArray element)
  std::uint32_t stamp;
  Seen seen;
};
static_assert(sizeof(DenseSeen) == 8);

}  // namespace

struct AStarWorkspace::Buffers {
  std::vector<Node> nodes;
  OpenList open;
  // Dense seen set: (layer, state) -> entry, valid when its stamp is this
  // search's generation. Beyond kDenseLimit entries the search uses a hash map.
  static constexpr std::size_t kDenseLimit = std::size_t{1} << 24;
  ZeroedArray<DenseSeen> dense;
  std::uint32_t generation = 0;
  // Starts a search needing `size` dense entries; false: use the hash map.
  bool start(std::size_t size) {
    nodes.clear();
    if (size > kDenseLimit) return false;
    if (size > dense.size() || generation == ~std::uint32_t{0}) {
      dense = ZeroedArray<DenseSeen>(std::max(size, std::min(kDenseLimit, 2 * dense.size())));
      generation = 0;
    }
    ++generation;
    return true;
  }
};

AStarWorkspace::AStarWorkspace() : buffers_(std::make_unique<Buffers>()) {}
AStarWorkspace::~AStarWorkspace() = default;

namespace {

class Search {
 public:
  Search(const MotionModel& model, DistanceTable& to_goal, const ReservationTable& table, int agent,
         const Deadline& deadline, const AStarLimits& limits, AStarWorkspace::Buffers& buffers)
      : model_(model),
        to_goal_(to_goal),
        table_(table),
        agent_(agent),
        deadline_(deadline),
        goal_(to_goal.goal()),
        hold_time_(table.earliest_hold_time(agent, goal_.cell)),
        t_static_(table.max_time() + 1),
        max_cost_(limits.max_cost < 0 ? std::numeric_limits<int>::max() : limits.max_cost),
        weight16_(static_cast<int>(std::lround(std::max(1.0, limits.weight) * 16))),
        wait_jumps_(limits.wait_jumps),
        max_expansions_(limits.max_expansions > 0 ? limits.max_expansions
                                                  : std::numeric_limits<std::int64_t>::max()),
        nodes_(buffers.nodes),
        open_(buffers.open),
        buffers_(buffers),
        dense_(buffers.start(model.num_states() * (static_cast<std::size_t>(t_static_) + 1))) {
    if (!dense_) seen_.emplace();
    // Weighted, nodes with f > max_cost are never pushed, so every priority
    // is at most w * max_cost (in 1/16 steps).
    const bool bounded = weight16_ != 16 && limits.max_cost >= 0 &&
                         limits.max_cost < OpenList::kMaxBuckets / weight16_;
    open_.start(bounded ? weight16_ * limits.max_cost : -1);
  }

  AStarResult run(const AgentState& start);

 private:
  std::uint64_t key(const AgentState& s, int t) const {
    const auto layer = static_cast<std::uint64_t>(std::min(t, t_static_));
    return static_cast<std::uint64_t>(model_.index(s)) * (static_cast<std::uint64_t>(t_static_) + 1) +
           layer;
  }
  std::size_t dense_index(const AgentState& s, int t) const {
    return static_cast<std::size_t>(std::min(t, t_static_)) * model_.num_states() + model_.index(s);
  }
  // The seen entry of (s, t), inserted with g = t if absent; second = inserted.
  std::pair<Seen*, bool> seen_try_emplace(const AgentState& s, int t) {
    if (!dense_) return seen_->try_emplace(key(s, t), Seen{t, 0});
    DenseSeen& d = buffers_.dense[dense_index(s, t)];
    if (d.stamp == buffers_.generation) return {&d.seen, false};
    d = DenseSeen{buffers_.generation, Seen{t, 0}};
    return {&d.seen, true};
  }
  // True when push(s, t) would drop the node as already seen (dense set only).
  bool seen_rejects(const AgentState& s, int t) const {
    if (!dense_) return false;
    const DenseSeen& d = buffers_.dense[dense_index(s, t)];
    return d.stamp == buffers_.generation && (d.seen.closed || d.seen.g <= t);
  }
  Seen& seen_at(const AgentState& s, int t) {
    if (!dense_) return seen_->at(key(s, t));
    return buffers_.dense[dense_index(s, t)].seen;
  }
  // f = max(g + h, hold time): the agent cannot finish before its hold time,
  // and this keeps the heuristic consistent.
  std::int32_t f_value(int g, int h) const { return std::max(g + h, hold_time_); }
  // The order of the open list: f itself, or with limits.weight w > 1 the
  // weighted max(g + w h, hold time) in 1/16 steps (f_value still bounds the cost).
  std::int32_t priority(int g, int h) const {
    if (weight16_ == 16) return f_value(g, h);
    return std::max(16 * g + weight16_ * h, 16 * hold_time_);
  }
  void push(const AgentState& s, int t, int parent, int h, bool plateau = false);
  void push_wait_jump(const Node& node, int index);
  void expand(int index);
  Path reconstruct(int index) const;

  const MotionModel& model_;
  DistanceTable& to_goal_;
  const ReservationTable& table_;
  const int agent_;
  const Deadline& deadline_;
  const AgentState goal_;
  const int hold_time_;
  const int t_static_;
  const int max_cost_;
  const int weight16_;
  const bool wait_jumps_;
  const std::int64_t max_expansions_;
  std::vector<Node>& nodes_;
  OpenList& open_;
  AStarWorkspace::Buffers& buffers_;
  const bool dense_;
  std::optional<FlatHashMap<Seen>> seen_;  // when !dense_
  AStarResult result_;
};

void Search::push(const AgentState& s, int t, int parent, int h, bool plateau) {
  // Paths through this node cost at least f: none of them is wanted.
  if (weight16_ != 16 && f_value(t, h) > max_cost_) return;
  const auto [seen, inserted] = seen_try_emplace(s, t);
  if (!inserted) {
    // Only merged layers (t >= T_static) can be reached again with a smaller g.
    if (seen->closed || seen->g <= t) return;
    seen->g = t;
  }
  nodes_.push_back(Node{s, t, parent});
  const std::int32_t order =
      plateau ? std::min(priority(t, h), priority(hold_time_, 0)) : priority(t, h);
  open_.push(OpenEntry{order, h, t, static_cast<std::int32_t>(nodes_.size() - 1)});
  ++result_.generated;
}

// SIPP-like wait on the hold-time plateau: an agent at rest on a cell that no
// other agent uses at or after t can wait there as long as it likes, so one
// node jumps to the latest useful time H - h (f stays H); without it the
// search advances one step per node and cannot reach a hold time in the
// thousands of steps within its expansion cap.
void Search::push_wait_jump(const Node& node, int index) {
  if (node.state.speed != 0) return;
  const int h = to_goal_.get(node.state);
  const int target = hold_time_ - h;
  if (target <= node.t + 1 || table_.last_reserved_step(node.state.cell) >= node.t) return;
  const int holder = table_.goal_holder(node.state.cell);
  if (holder >= 0 && holder != agent_) return;
  push(node.state, target, index, h, /*plateau=*/true);
}

void Search::expand(int index) {
  const Node node = nodes_[index];  // copy: push() may reallocate nodes_
  if (wait_jumps_) push_wait_jump(node, index);
  model_.for_each_successor(node.state, [&](const AgentState& next) {
    // Successors are valid states: no validity check in the table's get().
    const std::uint16_t h = to_goal_.get_index(model_.index(next));
    // Unreachable covers dead ends too: a state without a free stop path
    // cannot reach the goal (at rest), so it never gets a distance.
    if (h == DistanceTable::kUnreachable) return;
    // The cheap tests that push() would fail, before the reservation table's.
    if (weight16_ != 16 && f_value(node.t + 1, h) > max_cost_) return;
    if (seen_rejects(next, node.t + 1)) return;
    if (!table_.is_step_free(agent_, node.t, node.state, next)) return;
    push(next, node.t + 1, index, h);
  });
}

Path Search::reconstruct(int index) const {
  Path path;
  for (int i = index; i >= 0; i = nodes_[i].parent) {
    path.push_back(nodes_[i].state);
    // A wait jump: the parent's state at every step in between.
    const int p = nodes_[i].parent;
    if (p >= 0) {
      for (int t = nodes_[p].t + 1; t < nodes_[i].t; ++t) path.push_back(nodes_[p].state);
    }
  }
  std::reverse(path.begin(), path.end());
  return path;
}

AStarResult Search::run(const AgentState& start) {
  const std::uint16_t h0 = to_goal_.get(start);
  if (h0 == DistanceTable::kUnreachable || hold_time_ == ReservationTable::kNever) return result_;
  push(start, 0, -1, h0);
  while (!open_.empty()) {
    const OpenEntry top = open_.top();
    // f is a lower bound on the cost of every path left.
    if ((weight16_ == 16 && top.f > max_cost_) || result_.expansions >= max_expansions_) break;
    open_.pop();
    const Node& node = nodes_[top.node];
    Seen& seen = seen_at(node.state, node.t);
    if (seen.closed || seen.g < node.t) continue;  // stale entry
    seen.closed = -1;
    if ((++result_.expansions & 1023) == 0 && deadline_.expired()) {
      result_.status = AStarStatus::kTimeout;
      return result_;
    }
    if (node.state == goal_ && node.t >= hold_time_) {
      result_.status = AStarStatus::kFound;
      result_.path = reconstruct(top.node);
      return result_;
    }
    expand(top.node);
  }
  result_.status = deadline_.expired() ? AStarStatus::kTimeout : AStarStatus::kNoPath;
  return result_;
}

}  // namespace

AStarResult space_time_astar(const MotionModel& model, DistanceTable& to_goal,
                             const ReservationTable& table, int agent, const AgentState& start,
                             const Deadline& deadline, const AStarLimits& limits,
                             AStarWorkspace* workspace) {
  if (deadline.expired()) return AStarResult{AStarStatus::kTimeout, {}, 0, 0};
  if (workspace == nullptr) {
    AStarWorkspace local;
    return Search(model, to_goal, table, agent, deadline, limits, local.buffers()).run(start);
  }
  return Search(model, to_goal, table, agent, deadline, limits, workspace->buffers()).run(start);
}

}  // namespace mawpf
