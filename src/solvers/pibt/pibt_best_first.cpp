#include <algorithm>
#include <memory>

#include "mawpf/util/hash.hpp"
#include "solvers/pibt/pibt_generator.hpp"

// The generator's best-first calls (BestFirstCandidates) and the rule that
// turns them off.
namespace mawpf::pibt {

// Best-first calls give a call more free candidates than the full set (per
// (first, last) pair the free path of fewest moves, where the full set has
// one path, free or not). Where agents block each other often that feeds
// deep priority inheritance (random-64-64-20 at 400 agents: 8 to 13 PIBT
// calls per top-level call against 3 to 8 with the full set, and slower
// plans), so the generator goes back to the full set for good once its calls
// per top-level call pass best_first_switch_ratio.
void Generator::update_best_first_switch() {
  if (best_first_off_ || !params_.best_first ||
      stats_.top_level_calls < params_.best_first_switch_after)
    return;
  if (static_cast<double>(stats_.pibt_calls) <=
      params_.best_first_switch_ratio * static_cast<double>(stats_.top_level_calls))
    return;
  best_first_off_ = true;
  stats_.best_first_switched_at = stats_.calls;
}

// Group by group, each shuffled as far as it is tried, as plan_division_sort
// does with the ranked keys. Every candidate the search gives is free, so no
// free pass is needed: the search running out means none is left.
bool Generator::plan_best_first(int i) {
  ++stats_.best_first_calls;
  const auto level = static_cast<std::size_t>(depth_ - 1);
  while (best_first_calls_.size() <= level)
    best_first_calls_.push_back(std::make_unique<BestFirstCall>(paths_, horizon_));
  BestFirstCall& call = *best_first_calls_[level];
  call.search.begin((*from_)[i], dist_->agent(i), reservation_,
                    has_fixed_[i] ? &fixed_[i] : nullptr);
  const bool ok = try_best_first_groups(i, call);
  stats_.best_first_nodes += static_cast<long long>(call.search.nodes());
  return ok;
}

bool Generator::try_best_first_groups(int i, BestFirstCall& call) {
  const std::uint64_t salt = rng_();
  std::size_t tried = 0;
  while (call.search.next_group(call.group)) {
    std::vector<std::uint32_t>& group = call.group;
    for (std::size_t q = 0; q < group.size(); ++q, ++tried) {
      if (q + 1 < group.size())
        std::swap(group[q], group[q + below(mix64(salt + tried), group.size() - q)]);
      if (try_best_first(i, call.search, group[q])) return true;
      if (aborted_) return false;
    }
  }
  return false;
}

bool Generator::try_best_first(int i, const BestFirstCandidates& search, std::uint32_t leaf) {
  const std::span<AgentState> path = chosen(i);  // free: the search checked every step
  search.path(leaf, path);
  if (limits_pushes() && resting_pushes(i, path) > params_.push_limit) return false;
  return commit(i);
}

}  // namespace mawpf::pibt
