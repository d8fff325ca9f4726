#include "solvers/lns2/soft_astar.hpp"

#include <algorithm>
#include <utility>
#include <vector>

#include "search/flat_hash_map.hpp"

namespace mawpf {
namespace {

struct Node {
  AgentState state;
  bool terminal;  // the path ends here: collisions include the later goal crossings
  std::int32_t t;
  std::int32_t c;  // collisions so far
  std::int32_t parent;
};

// Open list as buckets by (collisions, f), LIFO inside a bucket (the newest,
// usually deepest, node first). With h consistent, the (c, f) of popped nodes
// never decreases (a step adds c >= 0, and f >= parent f when it adds none),
// so a cursor that only moves forward finds the minimum: O(1) per operation.
class BucketQueue {
 public:
  void push(int c, int f, std::int32_t node) {
    if (static_cast<int>(buckets_.size()) <= c) buckets_.resize(c + 1);
    auto& row = buckets_[c];
    if (static_cast<int>(row.size()) <= f) row.resize(f + 1);
    row[f].push_back(node);
    ++size_;
    if (c < c_ || (c == c_ && f < f_)) {  // never happens with a consistent h; stay correct anyway
      c_ = c;
      f_ = f;
    }
  }
  bool empty() const { return size_ == 0; }
  // Removes and returns a node of the smallest (c, f); the queue must not be empty.
  std::int32_t pop(int& c, int& f) {
    for (;;) {
      auto& row = buckets_[c_];
      while (f_ < static_cast<int>(row.size()) && row[f_].empty()) ++f_;
      if (f_ < static_cast<int>(row.size())) break;
      ++c_;
      f_ = 0;
    }
    c = c_;
    f = f_;
    const std::int32_t node = buckets_[c_][f_].back();
    buckets_[c_][f_].pop_back();
    --size_;
    return node;
  }

 private:
  std::vector<std::vector<std::vector<std::int32_t>>> buckets_;  // [c][f] -> node ids
  int c_ = 0, f_ = 0;
  std::size_t size_ = 0;
};

// Best (collisions, g) seen for a search key, and whether it was expanded.
struct Seen {
  std::int32_t c;
  std::int32_t g;
  bool closed;
};

bool better(std::int32_t c1, std::int32_t g1, std::int32_t c2, std::int32_t g2) {
  return c1 < c2 || (c1 == c2 && g1 < g2);
}

class SoftSearch {
 public:
  SoftSearch(const MotionModel& model, DistanceTable& to_goal, const ReservationTable& table,
             int agent, const Deadline& deadline, const SoftAStarLimits& limits)
      : model_(model),
        max_arrival_(limits.max_arrival),
        limits_(limits),
        to_goal_(to_goal),
        table_(table),
        agent_(agent),
        deadline_(deadline),
        goal_(to_goal.goal()),
        merge_layer_(limits.horizon_cap >= 0 ? std::min(limits.horizon_cap, table.max_time() + 1)
                                             : table.max_time() + 1) {
    build_goal_crossings();
  }

  SoftAStarResult run(const AgentState& start);

 private:
  std::uint64_t key(std::uint32_t state_index, int t) const {
    const auto layer = static_cast<std::uint64_t>(std::min(t, merge_layer_));
    return static_cast<std::uint64_t>(state_index) *
               (static_cast<std::uint64_t>(merge_layer_) + 1) +
           layer;
  }
  // crossings_[t]: collisions of holding the goal from time t on.
  void build_goal_crossings();
  int crossings_from(int t) const {
    return t < static_cast<int>(crossings_.size()) ? crossings_[t] : 0;
  }
  void push(const AgentState& s, std::uint32_t index, int t, int c, int parent, int h);
  void expand(int index);
  Path reconstruct(int index) const;

  const MotionModel& model_;
  int max_arrival_;
  const SoftAStarLimits limits_;
  DistanceTable& to_goal_;
  const ReservationTable& table_;
  const int agent_;
  const Deadline& deadline_;
  const AgentState goal_;
  const int merge_layer_;
  std::vector<int> crossings_;
  std::vector<Node> nodes_;
  BucketQueue open_;
  FlatHashMap<Seen> seen_;
  SoftAStarResult result_;
};

void SoftSearch::build_goal_crossings() {
  // Other agents' goal-holds never cover this goal (goals are distinct), so
  // only their path steps up to the cell's last reservation can cross it.
  const int last = table_.last_reserved_step(goal_.cell);
  crossings_.assign(static_cast<std::size_t>(last + 2), 0);
  for (int t = last; t >= 0; --t) {
    crossings_[t] = crossings_[t + 1] + table_.count_conflicts(agent_, t, goal_, goal_);
  }
}

void SoftSearch::push(const AgentState& s, std::uint32_t index, int t, int c, int parent, int h) {
  if (max_arrival_ >= 0 && t + h > max_arrival_) return;
  const auto [seen, inserted] = seen_.try_emplace(key(index, t), Seen{c, t, false});
  if (!inserted) {
    if (seen->closed || !better(c, t, seen->c, seen->g)) return;
    seen->c = c;
    seen->g = t;
  }
  nodes_.push_back(Node{s, false, t, c, parent});
  open_.push(c, t + h, static_cast<std::int32_t>(nodes_.size() - 1));
  ++result_.generated;
}

void SoftSearch::expand(int index) {
  const Node node = nodes_[index];  // copy: push() may reallocate nodes_
  model_.for_each_successor(node.state, [&](const AgentState& next) {
    // Successors are valid states, so the dense index needs no range check.
    const std::uint32_t next_index = model_.index(next);
    const std::uint16_t h = to_goal_.get_index(next_index);
    if (h == DistanceTable::kUnreachable) return;  // includes dead ends (no free stop path)
    if (max_arrival_ >= 0 && node.t + 1 + h > max_arrival_)
      return;  // before the costlier conflict count
    const int penalty = table_.count_conflicts(agent_, node.t, node.state, next);
    push(next, next_index, node.t + 1, node.c + penalty, index, h);
  });
}

Path SoftSearch::reconstruct(int index) const {
  Path path;
  for (int i = index; i >= 0; i = nodes_[i].parent) path.push_back(nodes_[i].state);
  std::reverse(path.begin(), path.end());
  return path;
}

SoftAStarResult SoftSearch::run(const AgentState& start) {
  const std::uint16_t h0 = to_goal_.get(start);
  if (h0 == DistanceTable::kUnreachable) return result_;
  if (max_arrival_ >= 0) max_arrival_ = std::max<int>(max_arrival_, h0);
  push(start, model_.index(start), 0, 0, -1, h0);
  while (!open_.empty()) {
    int top_c = 0, top_f = 0;
    const std::int32_t top = open_.pop(top_c, top_f);
    const Node node = nodes_[top];
    if (max_arrival_ >= 0 && top_f > max_arrival_) continue;  // beyond a tightened bound
    if (node.terminal) {  // popped with the fewest (collisions, T): the best end
      result_.status = AStarStatus::kFound;
      result_.path = reconstruct(node.parent);
      result_.collisions = node.c;
      return result_;
    }
    Seen& seen = seen_.at(key(model_.index(node.state), node.t));
    if (seen.closed || seen.c != node.c || seen.g != node.t) continue;  // stale entry
    seen.closed = true;
    // An expansion generates at most a handful of nodes; 16 is a safe margin.
    if (((++result_.expansions & 255) == 0 || seen_.grows_within(16)) && deadline_.expired()) {
      result_.status = AStarStatus::kTimeout;
      return result_;
    }
    if (limits_.max_expansions > 0 && result_.expansions > limits_.max_expansions) break;
    if (limits_.tight_arrival >= 0 && result_.expansions == limits_.tighten_after) {
      max_arrival_ = std::max<int>(limits_.tight_arrival, h0);
      if (top_f > max_arrival_) continue;
    }
    if (node.state == goal_) {
      const int later = crossings_from(node.t);
      if (later == 0) {
        result_.status = AStarStatus::kFound;
        result_.path = reconstruct(top);
        result_.collisions = node.c;
        return result_;
      }
      // Ending here costs the later crossings: queue that end as a terminal node.
      nodes_.push_back(Node{node.state, true, node.t, node.c + later, top});
      open_.push(node.c + later, node.t, static_cast<std::int32_t>(nodes_.size() - 1));
    }
    expand(top);
  }
  result_.status = deadline_.expired() ? AStarStatus::kTimeout : AStarStatus::kNoPath;
  return result_;
}

}  // namespace

SoftAStarResult soft_space_time_astar(const MotionModel& model, DistanceTable& to_goal,
                                      const ReservationTable& table, int agent,
                                      const AgentState& start, const Deadline& deadline,
                                      const SoftAStarLimits& limits) {
  if (deadline.expired()) {
    SoftAStarResult r;
    r.status = AStarStatus::kTimeout;
    return r;
  }
  return SoftSearch(model, to_goal, table, agent, deadline, limits).run(start);
}

}  // namespace mawpf
