// What --anytime adds to the LaCAM search: the LaCAM* bookkeeping of each new
// edge, and the search after the first solution (anytime.hpp drives it).
#include <algorithm>

#include "solvers/lacam/anytime.hpp"
#include "solvers/lacam/lacam_search.hpp"

namespace mawpf::lacam::detail {

// LaCAM* (lacam_star.hpp): the edge parent -> `to` (add_node runs right after
// load_top(parent), so top_config_ is its source). A known node reached again
// goes back on the stack once the first solution is found, as in LaCAM*.
void Search::star_record(const std::vector<Config>& edge, std::int32_t parent, std::int32_t to,
                         bool known) {
  const StarGraph::Edge e{parent, to, parent < 0 ? 0 : edge_loss(top_config_, edge, instance_->goals),
                          static_cast<std::uint32_t>(edges_.size() / std::max(n_, 1)),
                          static_cast<std::uint32_t>(edge.size() - 1)};
  if (!known) {
    std::int64_t h = 0;
    for (int i = 0; i < n_; ++i) h += dist_.agent(i).get(edge.back()[i]);
    return star_.add_node(e, h);
  }
  for (std::size_t t = 0; t + 1 < edge.size(); ++t) pack(edge[t], edges_);
  star_.link(e);
  if (after_first_ && !nodes_[to].exhausted()) open_.push_back(to);
}

// The first solution; with --anytime, improved until the deadline (anytime.hpp).
Result Search::solved(std::int32_t goal) {
  if (race_ != nullptr && !race_->claim_for_lacam()) return adopt(race_->take_lns2_plan(), race_->lns2_ms());
  std::vector<Config> plan = backtrack(goal);
  if (!options_->params.lacam.anytime) return finish(SolveStatus::kSolved, std::move(plan));
  const double first_ms = options_->deadline.elapsed_ms();
  goal_id_ = goal;
  reported_g_ = star_on_ ? star_.g(goal) : 0;
  star_.settle();  // the edges to known nodes seen so far may give cheaper ways in
  star_.set_rewire(true);
  after_first_ = star_on_;
  const StarPort port{[this](long long budget, long long best) { return star_search(budget, best); },
                      [this] { return open_.empty(); }};
  Stats extra;
  improve(*instance_, dist_, setup_.start_distances(), *options_, first_ms,
          star_on_ ? &port : nullptr, plan, extra);
  extra.set("star_rewirings", star_.rewirings());
  Result result = finish(SolveStatus::kSolved, std::move(plan));
  for (const auto& [key, value] : extra.entries()) result.stats.set(key, value);
  return result;
}

Result Search::adopt(std::vector<Config> plan, double first_ms) {
  Stats extra;
  improve(*instance_, dist_, setup_.start_distances(), *options_, first_ms, nullptr, plan, extra);
  Result result = finish(SolveStatus::kSolved, std::move(plan));
  for (const auto& [key, value] : extra.entries()) result.stats.set(key, value);
  return result;
}

// LaCAM* after the first solution: goal nodes and nodes that cannot beat
// `best_soc` are popped unexpanded; a cheaper way to the goal ends the call.
std::vector<Config> Search::star_search(long long budget, long long best_soc) {
  for (long long k = 0; k < budget && !open_.empty() && star_.g(goal_id_) >= reported_g_; ++k) {
    if (options_->deadline.expired()) break;
    const std::int32_t id = open_.back();
    if (is_goal(id) || star_.cannot_beat(id, best_soc)) {
      open_.pop_back();
      continue;
    }
    step(id);
  }
  if (star_.g(goal_id_) >= reported_g_) return {};
  reported_g_ = star_.g(goal_id_);
  return backtrack(goal_id_);
}

}  // namespace mawpf::lacam::detail
