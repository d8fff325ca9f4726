#pragma once
// LaCAM* bookkeeping (Okumura, IJCAI 2023) over the high-level nodes of a
// LaCAM search, identified by the search's dense node ids.
//
// Edge cost: the SoC contribution of one high-level edge, i.e. over each step
// Q_t -> Q_t+1 of the edge the number of agents that are not at their goal in
// both (the "sum of loss"; each agent's loss is at most its SPEC 5 cost, so
// g + h, with h the sum of the agents' remaining distances, bounds the SoC
// of every plan through a node from below, and pruning against the best SoC
// is safe). g is the least known cost from the root; `parent` is the edge
// that realises it. A known node reached again by a cheaper edge is rewired
// and the decrease is propagated to its descendants (Dijkstra over the known
// edges), so g and the goal's parent chain stay the least cost over the
// explored high-level graph.
#include <cstdint>
#include <limits>
#include <vector>

#include "mawpf/model/state.hpp"

namespace mawpf::lacam {

// Cost of the edge from -> edge[0] -> ... -> edge.back(): per step, the agents
// not at their goal at both ends.
std::int64_t edge_loss(const Config& from, const std::vector<Config>& edge, const Config& goals);

class StarGraph {
 public:
  static constexpr long long kInfinite = std::numeric_limits<long long>::max() / 4;

  struct Edge {
    std::int32_t from = -1;  // -1: none (the root's parent)
    std::int32_t to = -1;
    std::int64_t cost = 0;
    // The edge's intermediate configurations in the search's edge store (macro).
    std::uint32_t edge_begin = 0;
    std::uint32_t edge_count = 0;
  };

  // `rewire`: decreases propagate at once (after the first solution); else
  // edges are only recorded until settle() (the search before its first
  // solution must not change).
  void set_rewire(bool on) { rewire_ = on; }
  // Node edge.to (== the number of nodes so far) created by `edge` (from = -1: the root).
  void add_node(const Edge& edge, std::int64_t h);
  // A known node reached again by `edge`: recorded; rewires edge.to when cheaper.
  void link(const Edge& edge);
  // Recomputes every g from the root over all recorded edges.
  void settle();

  std::int64_t g(std::int32_t id) const { return g_[id]; }
  std::int64_t h(std::int32_t id) const { return h_[id]; }
  // The edge that realises g(id).
  const Edge& parent(std::int32_t id) const { return parent_[id]; }
  bool cannot_beat(std::int32_t id, long long best) const { return g_[id] + h_[id] >= best; }
  long long rewirings() const { return rewirings_; }

 private:
  // Dijkstra from `sources` (whose g just dropped) over the out-edges.
  void propagate(std::vector<std::int32_t> sources);

  bool rewire_ = false;
  std::vector<std::int64_t> g_, h_;
  std::vector<Edge> parent_;
  std::vector<std::vector<Edge>> out_;
  long long rewirings_ = 0;
};

}  // namespace mawpf::lacam
