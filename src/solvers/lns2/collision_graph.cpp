#include "solvers/lns2/collision_graph.hpp"

#include <algorithm>

namespace mawpf {
namespace {

// The agent's state at time t, holding the last state after the path ends.
const AgentState& state_at(const Path& p, std::size_t t) { return p[std::min(t, p.size() - 1)]; }

}  // namespace

int first_collision(const MotionModel& model, const Path& a, const Path& b) {
  if (a.empty() || b.empty()) return -1;
  const CollisionRule rule(model.params());
  // With a single state each, step 0 (both staying) still tells whether they share a cell.
  const std::size_t steps = std::max<std::size_t>(1, std::max(a.size(), b.size()) - 1);
  for (std::size_t t = 0; t < steps; ++t) {
    if (rule.collide(model.footprint(state_at(a, t), state_at(a, t + 1)),
                     model.footprint(state_at(b, t), state_at(b, t + 1)))) {
      return static_cast<int>(t);
    }
  }
  return -1;
}

bool CollisionGraph::has_edge(int a, int b) const {
  return std::binary_search(adjacency_[a].begin(), adjacency_[a].end(), b);
}

void CollisionGraph::add_edge(int a, int b) {
  if (a == b || has_edge(a, b)) return;
  adjacency_[a].insert(std::lower_bound(adjacency_[a].begin(), adjacency_[a].end(), b), b);
  adjacency_[b].insert(std::lower_bound(adjacency_[b].begin(), adjacency_[b].end(), a), a);
  ++num_pairs_;
}

void CollisionGraph::remove_edge(int a, int b) {
  if (!has_edge(a, b)) return;
  adjacency_[a].erase(std::lower_bound(adjacency_[a].begin(), adjacency_[a].end(), b));
  adjacency_[b].erase(std::lower_bound(adjacency_[b].begin(), adjacency_[b].end(), a));
  --num_pairs_;
}

void CollisionGraph::isolate(int agent) {
  const std::vector<int> others = adjacency_[agent];
  for (int other : others) remove_edge(agent, other);
}

std::vector<int> CollisionGraph::colliding_agents() const {
  std::vector<int> out;
  for (int i = 0; i < num_agents(); ++i) {
    if (!adjacency_[i].empty()) out.push_back(i);
  }
  return out;
}

std::vector<int> CollisionGraph::component(int agent) const {
  std::vector<char> seen(adjacency_.size(), 0);
  std::vector<int> out = {agent}, stack = {agent};
  seen[agent] = 1;
  while (!stack.empty()) {
    const int a = stack.back();
    stack.pop_back();
    for (int b : adjacency_[a]) {
      if (seen[b]) continue;
      seen[b] = 1;
      out.push_back(b);
      stack.push_back(b);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

PathPool::PathPool(const MotionModel& model, int num_agents)
    : model_(&model),
      paths_(num_agents),
      cell_list_(static_cast<std::size_t>(model.grid().num_cells())),
      stamp_(num_agents, 0) {}

void PathPool::index_path(int agent, const Path& path, bool add) {
  if (path.empty()) return;
  std::vector<int> cells = {path.back().cell};
  for (std::size_t t = 0; t + 1 < path.size(); ++t) {
    model_->footprint(path[t], path[t + 1]).for_each_swept([&](int c) { cells.push_back(c); });
  }
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  for (int c : cells) {
    std::vector<int>& list = list_of(c);
    if (add) {
      list.push_back(agent);
      continue;
    }
    const auto it = std::find(list.begin(), list.end(), agent);
    if (it != list.end()) list.erase(it);  // keeps the order: scans stay deterministic
  }
}

void PathPool::set_path(int agent, Path path) {
  index_path(agent, paths_[agent], false);
  paths_[agent] = std::move(path);
  index_path(agent, paths_[agent], true);
}

Path PathPool::take_path(int agent) {
  index_path(agent, paths_[agent], false);
  Path out = std::move(paths_[agent]);
  paths_[agent].clear();
  return out;
}

int PathPool::makespan() const {
  std::size_t longest = 1;
  for (const Path& p : paths_) longest = std::max(longest, p.size());
  return static_cast<int>(longest) - 1;
}

template <class F>
void PathPool::for_each_candidate(int agent, const Path& path, F&& f) const {
  if (path.empty()) return;
  if (++stamp_value_ == 0) {  // wrapped: reset the scratch
    std::fill(stamp_.begin(), stamp_.end(), 0);
    stamp_value_ = 1;
  }
  auto visit_cell = [&](int c) {
    for (int j : agents_on_cell(c)) {
      if (j == agent || stamp_[j] == stamp_value_) continue;
      stamp_[j] = stamp_value_;
      f(j);
    }
  };
  visit_cell(path.back().cell);
  for (std::size_t t = 0; t + 1 < path.size(); ++t) {
    model_->footprint(path[t], path[t + 1]).for_each_swept(visit_cell);
  }
}

std::vector<int> PathPool::colliding_with(int agent) const {
  return colliding_with(agent, paths_[agent]);
}

std::vector<int> PathPool::colliding_with(int agent, const Path& path) const {
  std::vector<int> out;
  for_each_candidate(agent, path, [&](int j) {
    if (first_collision(*model_, path, paths_[j]) >= 0) out.push_back(j);
  });
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<int> PathPool::colliding_with_step(int agent, int t, const AgentState& from,
                                               const AgentState& to) const {
  const Path step = {from, to};
  const StepFootprint mine = model_->footprint(from, to);
  const CollisionRule rule(model_->params());
  std::vector<int> out;
  for_each_candidate(agent, step, [&](int j) {
    const Path& p = paths_[j];
    const auto tt = static_cast<std::size_t>(t);
    if (rule.collide(mine, model_->footprint(state_at(p, tt), state_at(p, tt + 1)))) out.push_back(j);
  });
  std::sort(out.begin(), out.end());
  return out;
}

CollisionGraph PathPool::build_graph() const {
  CollisionGraph graph(num_agents());
  for (int i = 0; i < num_agents(); ++i) {
    for (int j : colliding_with(i)) {
      if (j > i) graph.add_edge(i, j);
    }
  }
  return graph;
}

}  // namespace mawpf
