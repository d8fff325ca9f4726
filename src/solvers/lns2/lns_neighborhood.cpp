#include "solvers/lns2/lns_neighborhood.hpp"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <stdexcept>

namespace mawpf {
namespace {

bool contains(const std::vector<int>& v, int x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

void insert_sorted(std::vector<int>& v, int x) {
  const auto it = std::lower_bound(v.begin(), v.end(), x);
  if (it == v.end() || *it != x) v.insert(it, x);
}

int wanted(const NeighborhoodContext& ctx) { return std::min(ctx.size, ctx.pool.num_agents()); }

// Adds agents met by random walks from random members until `members` has N
// agents or `max_failures` walks in a row met nobody new.
void grow_by_walks(const NeighborhoodContext& ctx, std::vector<int>& members,
                   const WalkFilter& filter) {
  int failures = 0;
  const int max_failures = 2 * wanted(ctx) + 4;
  while (static_cast<int>(members.size()) < wanted(ctx) && failures < max_failures) {
    const int from = members[ctx.rng() % members.size()];
    if (!ctx.pool.has_path(from)) {
      ++failures;
      continue;
    }
    const int hit = random_walk_hit(ctx, from, members, filter);
    if (hit < 0) {
      ++failures;
      continue;
    }
    insert_sorted(members, hit);
    failures = 0;
  }
}

}  // namespace

std::string to_string(NeighborhoodKind kind) {
  switch (kind) {
    case NeighborhoodKind::kCollision:
      return "collision";
    case NeighborhoodKind::kRandomWalk:
      return "randomwalk";
    case NeighborhoodKind::kRandom:
      return "random";
    case NeighborhoodKind::kIntersection:
      return "intersection";
    case NeighborhoodKind::kGoal:
      return "goal";
    case NeighborhoodKind::kBlockers:
      return "blockers";
  }
  return "random";
}

std::vector<NeighborhoodKind> repair_kinds(Lns2Neighborhood choice) {
  switch (choice) {
    case Lns2Neighborhood::kAdaptive:
      return {NeighborhoodKind::kCollision, NeighborhoodKind::kRandomWalk, NeighborhoodKind::kRandom};
    case Lns2Neighborhood::kCollision: return {NeighborhoodKind::kCollision};
    case Lns2Neighborhood::kRandomWalk: return {NeighborhoodKind::kRandomWalk};
    case Lns2Neighborhood::kRandom: return {NeighborhoodKind::kRandom};
  }
  return {NeighborhoodKind::kCollision, NeighborhoodKind::kRandomWalk, NeighborhoodKind::kRandom};
}

std::vector<NeighborhoodKind> refine_kinds(Lns2Neighborhood choice) {
  if (choice == Lns2Neighborhood::kRandomWalk) return {NeighborhoodKind::kRandomWalk};
  if (choice == Lns2Neighborhood::kRandom) return {NeighborhoodKind::kRandom};
  return {NeighborhoodKind::kRandomWalk, NeighborhoodKind::kRandom};
}

int pick_most_delayed(const std::function<int(int)>& delay, std::vector<char>& tabu) {
  for (int round = 0; round < 2; ++round) {
    int best = -1, best_delay = 0;
    for (int a = 0; a < static_cast<int>(tabu.size()); ++a) {
      const int d = delay(a);
      if (d > best_delay && !tabu[a]) {
        best = a;
        best_delay = d;
      }
    }
    if (best >= 0) {
      tabu[best] = 1;
      return best;
    }
    std::fill(tabu.begin(), tabu.end(), 0);  // every delayed agent was a seed: start over
  }
  return -1;
}

int random_walk_hit(const NeighborhoodContext& ctx, int agent, const std::vector<int>& exclude,
                    const WalkFilter& filter) {
  const Path& path = ctx.pool.path(agent);
  if (path.empty()) return -1;
  int t = static_cast<int>(ctx.rng() % path.size());
  AgentState s = path[t];
  const int end = ctx.pool.makespan() + 1;  // beyond it every agent rests at its goal
  std::vector<AgentState> options;
  std::vector<int> hits;
  for (; t <= end; ++t) {
    options.clear();
    ctx.model.for_each_successor(s, [&](const AgentState& next) {
      if (!filter || filter(agent, next, t + 1)) options.push_back(next);
    });
    if (options.empty()) return -1;
    const AgentState next = options[ctx.rng() % options.size()];
    hits.clear();
    for (int j : ctx.pool.colliding_with_step(agent, t, s, next)) {
      if (!contains(exclude, j)) hits.push_back(j);
    }
    if (!hits.empty()) return hits[ctx.rng() % hits.size()];
    s = next;
  }
  return -1;
}

std::vector<int> collision_neighborhood(const NeighborhoodContext& ctx, const WalkFilter& filter) {
  const std::vector<int> colliding = ctx.graph.colliding_agents();
  if (colliding.empty()) return {};
  const int v = colliding[ctx.rng() % colliding.size()];
  const std::vector<int> comp = ctx.graph.component(v);
  if (static_cast<int>(comp.size()) <= wanted(ctx)) {
    std::vector<int> members = comp;
    grow_by_walks(ctx, members, filter);
    return members;
  }
  // Random walk on the component's edges (it has more than N agents, so it ends).
  std::vector<int> members;
  int a = comp[ctx.rng() % comp.size()];
  insert_sorted(members, a);
  for (long long steps = 0;
       static_cast<int>(members.size()) < wanted(ctx) && steps < 1000LL * wanted(ctx); ++steps) {
    const std::vector<int>& next = ctx.graph.neighbors(a);
    a = next[ctx.rng() % next.size()];
    insert_sorted(members, a);
  }
  return members;
}

std::vector<int> random_walk_neighborhood(const NeighborhoodContext& ctx, int seed,
                                          const WalkFilter& filter) {
  std::vector<int> members = {seed};
  grow_by_walks(ctx, members, filter);
  return members;
}

std::vector<int> random_neighborhood(const NeighborhoodContext& ctx, int seed) {
  std::vector<int> all(ctx.pool.num_agents());
  std::iota(all.begin(), all.end(), 0);
  std::vector<int> members;
  if (seed >= 0) {
    members.push_back(seed);
    all.erase(all.begin() + seed);
  }
  // Partial Fisher-Yates: the first k entries become a uniform sample.
  const std::size_t need = static_cast<std::size_t>(wanted(ctx)) - members.size();
  for (std::size_t i = 0; i < need && i < all.size(); ++i) {
    std::swap(all[i], all[i + ctx.rng() % (all.size() - i)]);
    members.push_back(all[i]);
  }
  std::sort(members.begin(), members.end());
  return members;
}

namespace {

int passable_neighbours(const Grid& grid, int cell) {
  const int x = grid.x(cell), y = grid.y(cell);
  return grid.passable(x + 1, y) + grid.passable(x - 1, y) + grid.passable(x, y + 1) +
         grid.passable(x, y - 1);
}

}  // namespace

namespace {

// Agents on the intersection cells nearest to `start` (breadth-first over the
// grid), added to `members` until N.
void add_agents_near(const NeighborhoodContext& ctx, int start, std::vector<int>& members) {
  const Grid& grid = ctx.model.grid();
  std::vector<char> seen(grid.num_cells(), 0);
  std::vector<int> queue = {start};
  seen[start] = 1;
  for (std::size_t head = 0; head < queue.size() && static_cast<int>(members.size()) < wanted(ctx);
       ++head) {
    const int cell = queue[head];
    if (passable_neighbours(grid, cell) >= 3) {
      for (int j : ctx.pool.agents_on_cell(cell)) {
        if (static_cast<int>(members.size()) >= wanted(ctx)) break;
        insert_sorted(members, j);
      }
    }
    const int x = grid.x(cell), y = grid.y(cell);
    const int next[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
    for (const auto& [nx, ny] : next) {
      if (!grid.passable(nx, ny) || seen[grid.cell(nx, ny)]) continue;
      seen[grid.cell(nx, ny)] = 1;
      queue.push_back(grid.cell(nx, ny));
    }
  }
}

}  // namespace

std::vector<int> intersection_neighborhood(const NeighborhoodContext& ctx, int seed) {
  std::vector<int> members = {seed};
  const Path& path = ctx.pool.path(seed);
  if (!path.empty()) add_agents_near(ctx, path[ctx.rng() % path.size()].cell, members);
  return members;
}


AdaptiveSelector::AdaptiveSelector(std::vector<NeighborhoodKind> kinds, double reaction,
                                   double decay)
    : kinds_(std::move(kinds)), weights_(kinds_.size(), 1.0), reaction_(reaction), decay_(decay) {}

NeighborhoodKind AdaptiveSelector::choose(std::mt19937_64& rng) {
  const double sum = std::accumulate(weights_.begin(), weights_.end(), 0.0);
  const double r = uniform01(rng) * sum;
  // With a minimum share m each kind gets m + (1 - K m) of its weight's share.
  const double k_count = static_cast<double>(kinds_.size());
  const double m = min_share_ * k_count <= 1.0 ? min_share_ : 1.0 / k_count;
  double threshold = 0.0;
  last_ = kinds_.size() - 1;
  for (std::size_t k = 0; k < kinds_.size(); ++k) {
    threshold += m == 0.0 ? weights_[k] : (m + (1 - k_count * m) * weights_[k] / sum) * sum;
    if (r < threshold) {
      last_ = k;
      break;
    }
  }
  return kinds_[last_];
}

void AdaptiveSelector::update(double improvement, int neighborhood_size) {
  double& w = weights_[last_];
  if (improvement > 0 && neighborhood_size > 0) {
    w = reaction_ * improvement / neighborhood_size + (1 - reaction_) * w;
  } else {
    w = (1 - decay_) * w;
  }
  // Keep every heuristic selectable: a weight that decayed to nothing could never recover.
  w = std::max(w, 1e-6);
}

std::string AdaptiveSelector::describe() const {
  const double sum = std::accumulate(weights_.begin(), weights_.end(), 0.0);
  std::string out;
  for (std::size_t k = 0; k < kinds_.size(); ++k) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%s%s:%.3f", k ? "," : "", to_string(kinds_[k]).c_str(),
                  sum > 0 ? weights_[k] / sum : 0.0);
    out += buffer;
  }
  return out;
}

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace mawpf
