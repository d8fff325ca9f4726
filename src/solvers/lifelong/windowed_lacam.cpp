// Windowed LaCAM (see windowed_lacam.hpp).
#include "solvers/lifelong/windowed_lacam.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "mawpf/util/hash.hpp"
#include "mawpf/util/shuffle.hpp"

namespace mawpf::lifelong {
namespace {

std::uint64_t config_hash(const Config& q) {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL;
  for (const AgentState& s : q) h = mix64(h ^ state_word(s));
  return h;
}

}  // namespace

WindowedLacam::WindowedLacam(const Instance& instance, DistanceTables& dist, pibt::Generator& generator,
                             int window, long long nodes, std::uint64_t seed)
    : instance_(&instance),
      model_(instance.model.get()),
      dist_(&dist),
      generator_(&generator),
      window_(std::max(window, 1)),
      budget_(std::max(nodes, 1LL)),
      rng_(seed ^ 0x1acaULL) {}

long long WindowedLacam::h_of(const Config& q) {
  long long h = 0;
  for (int i = 0; i < static_cast<int>(q.size()); ++i) h += dist_->get(i, q[i]);
  return h;
}

bool WindowedLacam::seen(const Config& q) const {
  const auto [lo, hi] = seen_.equal_range(config_hash(q));
  for (auto it = lo; it != hi; ++it) {
    if (nodes_[it->second].q == q) return true;
  }
  return false;
}

std::int32_t WindowedLacam::add_node(Config q, std::int32_t parent, std::vector<double> priorities) {
  const auto id = static_cast<std::int32_t>(nodes_.size());
  Node node;
  node.parent = parent;
  node.depth = parent < 0 ? 0 : nodes_[parent].depth + 1;
  node.h = h_of(q);
  node.order = pibt::priority_order(priorities);
  node.priorities = std::move(priorities);
  node.tree.push_back(LowNode{-1, 0, AgentState{}});
  seen_.emplace(config_hash(q), id);
  node.q = std::move(q);
  nodes_.push_back(std::move(node));
  ++stats_.nodes;
  return id;
}

// Children of constraint node `low`: the next agent in priority order fixed
// to each of its successors that can still brake and reach its goal.
void WindowedLacam::expand_low(Node& node, std::size_t low) {
  const int depth = node.tree[low].depth;
  if (depth >= static_cast<int>(node.q.size())) return;
  const int agent = node.order[depth];
  const auto first = static_cast<std::ptrdiff_t>(node.tree.size());
  DistanceTable& table = dist_->agent(agent);
  pibt::for_each_live_successor(*model_, table, node.q[agent], [&](const AgentState& next) {
    node.tree.push_back(LowNode{static_cast<std::int32_t>(low), depth + 1, next});
  });
  portable_shuffle(node.tree.begin() + first, node.tree.end(), rng_);
}

void WindowedLacam::collect_constraints(const Node& node, std::size_t low) {
  constraints_.clear();
  for (auto k = static_cast<std::int32_t>(low); k >= 0 && node.tree[k].depth > 0; k = node.tree[k].parent) {
    const LowNode& c = node.tree[k];
    constraints_.push_back(pibt::Constraint{node.order[c.depth - 1], c.state});
  }
}

// Deeper first, then the smaller sum of distances.
bool WindowedLacam::better(std::int32_t a, std::int32_t b) const {
  if (nodes_[a].depth != nodes_[b].depth) return nodes_[a].depth > nodes_[b].depth;
  return nodes_[a].h < nodes_[b].h;
}

bool WindowedLacam::plan(const Config& from, const std::vector<double>& priorities, const Deadline& deadline,
                         std::vector<Config>& out) {
  ++stats_.searches;
  nodes_.clear();
  seen_.clear();
  add_node(from, -1, priorities);
  const long long root_h = nodes_[0].h;
  std::vector<std::int32_t> open{0};
  std::int32_t best = 0;
  long long calls = 0;
  while (!open.empty() && calls < budget_ && !deadline.expired()) {
    const std::int32_t id = open.back();
    if (nodes_[id].depth >= window_ || nodes_[id].head == nodes_[id].tree.size()) {
      open.pop_back();
      continue;
    }
    const std::size_t low = nodes_[id].head++;
    expand_low(nodes_[id], low);
    collect_constraints(nodes_[id], low);
    ++calls;
    ++stats_.generator_calls;
    if (!generator_->generate(nodes_[id].q, nodes_[id].order, constraints_, edge_, deadline)) continue;
    if (seen(edge_[0])) continue;
    // PIBT's priorities one step on: +1 away from the goal, back to the fraction on it.
    std::vector<double> next = nodes_[id].priorities;
    for (std::size_t i = 0; i < next.size(); ++i) {
      if (dist_->get(static_cast<int>(i), edge_[0][i]) == 0) {
        next[i] -= std::floor(next[i]);
      } else {
        next[i] += 1.0;
      }
    }
    const std::int32_t child = add_node(edge_[0], id, std::move(next));
    if (better(child, best)) best = child;
    if (nodes_[child].depth >= window_ && nodes_[child].h < root_h) {
      ++stats_.goals;
      break;
    }
    open.push_back(child);
  }
  if (best == 0) return false;
  out.assign(static_cast<std::size_t>(nodes_[best].depth), Config{});
  for (std::int32_t k = best; k > 0; k = nodes_[k].parent) out[nodes_[k].depth - 1] = nodes_[k].q;
  return true;
}

}  // namespace mawpf::lifelong
