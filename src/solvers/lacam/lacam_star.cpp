#include "solvers/lacam/lacam_star.hpp"

#include <functional>
#include <queue>
#include <utility>

namespace mawpf::lacam {

std::int64_t edge_loss(const Config& from, const std::vector<Config>& edge, const Config& goals) {
  std::int64_t cost = 0;
  const Config* prev = &from;
  for (const Config& q : edge) {
    for (std::size_t i = 0; i < q.size(); ++i) {
      if (!((*prev)[i] == goals[i] && q[i] == goals[i])) ++cost;
    }
    prev = &q;
  }
  return cost;
}

void StarGraph::add_node(const Edge& edge, std::int64_t h) {
  g_.push_back(edge.from < 0 ? 0 : g_[edge.from] + edge.cost);
  h_.push_back(h);
  parent_.push_back(edge);
  out_.emplace_back();
  if (edge.from >= 0) out_[edge.from].push_back(edge);
}

void StarGraph::link(const Edge& edge) {
  out_[edge.from].push_back(edge);
  if (!rewire_ || g_[edge.from] + edge.cost >= g_[edge.to]) return;
  g_[edge.to] = g_[edge.from] + edge.cost;
  parent_[edge.to] = edge;
  ++rewirings_;
  propagate({edge.to});
}

void StarGraph::settle() {
  std::fill(g_.begin(), g_.end(), kInfinite);
  if (g_.empty()) return;
  g_[0] = 0;
  propagate({0});
}

void StarGraph::propagate(std::vector<std::int32_t> sources) {
  using Entry = std::pair<std::int64_t, std::int32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  for (std::int32_t s : sources) queue.push({g_[s], s});
  while (!queue.empty()) {
    const auto [g, u] = queue.top();
    queue.pop();
    if (g != g_[u]) continue;  // stale
    for (const Edge& e : out_[u]) {
      if (g + e.cost >= g_[e.to]) continue;
      g_[e.to] = g + e.cost;
      parent_[e.to] = e;
      queue.push({g_[e.to], e.to});
    }
  }
}

}  // namespace mawpf::lacam
