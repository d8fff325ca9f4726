#include "mawpf/search/space_time_astar.hpp"

#include <algorithm>
#include <queue>
#include <vector>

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
  std::int32_t g;
  std::int32_t node;
};

// Pops the smallest f; among equal f the deeper node (larger g), which reaches
// the goal sooner; then the newer node, so that the order is deterministic.
struct OpenOrder {
  bool operator()(const OpenEntry& a, const OpenEntry& b) const {
    if (a.f != b.f) return a.f > b.f;
    if (a.g != b.g) return a.g < b.g;
    return a.node < b.node;
  }
};

// Best g seen for a (state, capped t) key, and whether it was expanded.
struct Seen {
  std::int32_t g;
  bool closed;
};

class Search {
 public:
  Search(const MotionModel& model, DistanceTable& to_goal, const ReservationTable& table, int agent,
         const Deadline& deadline)
      : model_(model),
        to_goal_(to_goal),
        table_(table),
        agent_(agent),
        deadline_(deadline),
        goal_(to_goal.goal()),
        hold_time_(table.earliest_hold_time(agent, goal_.cell)),
        t_static_(table.max_time() + 1) {}

  AStarResult run(const AgentState& start);

 private:
  std::uint64_t key(const AgentState& s, int t) const {
    const auto layer = static_cast<std::uint64_t>(std::min(t, t_static_));
    return static_cast<std::uint64_t>(model_.index(s)) * (static_cast<std::uint64_t>(t_static_) + 1) +
           layer;
  }
  // f = max(g + h, hold time): the agent cannot finish before its hold time,
  // and this keeps the heuristic consistent.
  std::int32_t f_value(int g, int h) const { return std::max(g + h, hold_time_); }
  void push(const AgentState& s, int t, int parent, int h);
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
  std::vector<Node> nodes_;
  std::priority_queue<OpenEntry, std::vector<OpenEntry>, OpenOrder> open_;
  FlatHashMap<Seen> seen_;
  AStarResult result_;
};

void Search::push(const AgentState& s, int t, int parent, int h) {
  const auto [seen, inserted] = seen_.try_emplace(key(s, t), Seen{t, false});
  if (!inserted) {
    // Only merged layers (t >= T_static) can be reached again with a smaller g.
    if (seen->closed || seen->g <= t) return;
    seen->g = t;
  }
  nodes_.push_back(Node{s, t, parent});
  open_.push(OpenEntry{f_value(t, h), t, static_cast<std::int32_t>(nodes_.size() - 1)});
  ++result_.generated;
}

void Search::expand(int index) {
  const Node node = nodes_[index];  // copy: push() may reallocate nodes_
  model_.for_each_successor(node.state, [&](const AgentState& next) {
    const std::uint16_t h = to_goal_.get(next);
    // Unreachable covers dead ends too: a state without a free stop path
    // cannot reach the goal (at rest), so it never gets a distance.
    if (h == DistanceTable::kUnreachable) return;
    if (!table_.is_step_free(agent_, node.t, node.state, next)) return;
    push(next, node.t + 1, index, h);
  });
}

Path Search::reconstruct(int index) const {
  Path path;
  for (int i = index; i >= 0; i = nodes_[i].parent) path.push_back(nodes_[i].state);
  std::reverse(path.begin(), path.end());
  return path;
}

AStarResult Search::run(const AgentState& start) {
  const std::uint16_t h0 = to_goal_.get(start);
  if (h0 == DistanceTable::kUnreachable || hold_time_ == ReservationTable::kNever) return result_;
  push(start, 0, -1, h0);
  while (!open_.empty()) {
    const OpenEntry top = open_.top();
    open_.pop();
    const Node& node = nodes_[top.node];
    Seen& seen = seen_.at(key(node.state, node.t));
    if (seen.closed || seen.g < node.t) continue;  // stale entry
    seen.closed = true;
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
                             const Deadline& deadline) {
  if (deadline.expired()) return AStarResult{AStarStatus::kTimeout, {}, 0, 0};
  return Search(model, to_goal, table, agent, deadline).run(start);
}

}  // namespace mawpf
