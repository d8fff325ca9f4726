#include "solvers/pibt/pibt_generator.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "mawpf/util/hash.hpp"

namespace mawpf::pibt {
namespace {

// Candidate sort key, ascending: distance | moves | random tie-break | index.
constexpr int kIndexBits = 24;
constexpr int kTieBits = 18;
constexpr int kMovesBits = 6;
constexpr std::uint64_t kIndexMask = (std::uint64_t{1} << kIndexBits) - 1;
constexpr std::uint64_t kTieMask = (std::uint64_t{1} << kTieBits) - 1;

int effective_horizon(const PibtParams& params) {
  return params.variant == PibtVariant::kClassic ? 1 : params.horizon;
}

}  // namespace

Generator::Generator(const Instance& instance, DistanceTables& dist, const PibtParams& params,
                     std::uint64_t seed, const Deadline* deadline)
    : instance_(&instance),
      model_(instance.model.get()),
      dist_(&dist),
      params_(params),
      horizon_(effective_horizon(params)),
      n_(instance.num_agents()),
      rng_(seed),
      paths_(*instance.model, horizon_, params.prune, static_cast<std::size_t>(std::max(params.candidate_cache_mb, 1)) << 20,
             deadline),
      reservation_(*instance.model, horizon_),
      planned_(n_, 0),
      chosen_(static_cast<std::size_t>(n_) * horizon_),
      chain_ids_(static_cast<std::size_t>(horizon_)),
      default_(static_cast<std::size_t>(n_) * horizon_),
      fixed_(n_),
      has_fixed_(n_, 0),
      rankings_(n_),
      touch_head_(static_cast<std::size_t>(instance.grid->num_cells())),
      resting_at_(static_cast<std::size_t>(instance.grid->num_cells())) {
  if (params_.sort_k < 1) params_.sort_k = 1;
}

void Generator::setup(const Config& from, std::span<const Constraint> constraints) {
  from_ = &from;
  aborted_ = false;
  std::fill(planned_.begin(), planned_.end(), 0);
  for (const Constraint& c : constraints) {
    fixed_[c.agent] = c.first;
    has_fixed_[c.agent] = 1;
  }
  for (int i = 0; i < n_; ++i) {
    auto out = std::span<AgentState>(default_.data() + i * horizon_, static_cast<std::size_t>(horizon_));
    if (has_fixed_[i]) {
      out[0] = fixed_[i];
      paths_.stop_path(fixed_[i], out.subspan(1));
    } else {
      paths_.stop_path(from[i], out);
      if (from[i].speed == 0) resting_at_[from[i].cell] = i + 1;
    }
  }
  build_touch_index();
}

void Generator::build_touch_index() {
  touch_pairs_.clear();
  for (int i = 0; i < n_; ++i) {
    const std::size_t first = touch_pairs_.size();
    reservation_.for_each_cell((*from_)[i], fallback(i), [&](int c) { touch_pairs_.emplace_back(c, i); });
    // Drop repeats of the same cell (a resting agent touches its cell L times).
    std::sort(touch_pairs_.begin() + static_cast<std::ptrdiff_t>(first), touch_pairs_.end());
    touch_pairs_.erase(std::unique(touch_pairs_.begin() + static_cast<std::ptrdiff_t>(first), touch_pairs_.end()),
                       touch_pairs_.end());
  }
  std::sort(touch_pairs_.begin(), touch_pairs_.end());
  for (std::size_t k = 0; k < touch_pairs_.size(); ++k) {
    if (k == 0 || touch_pairs_[k].first != touch_pairs_[k - 1].first) {
      touch_head_[touch_pairs_[k].first] = static_cast<std::int32_t>(k) + 1;
    }
  }
}

void Generator::teardown(std::span<const Constraint> constraints) {
  reservation_.clear();
  for (int i = 0; i < n_; ++i) resting_at_[(*from_)[i].cell] = 0;
  for (const auto& [cell, agent] : touch_pairs_) touch_head_[cell] = 0;
  touch_pairs_.clear();
  for (const Constraint& c : constraints) has_fixed_[c.agent] = 0;
  planned_stack_.clear();
  keys_.clear();
  from_ = nullptr;
}

bool Generator::generate(const Config& from, std::span<const int> order,
                         std::span<const Constraint> constraints, std::vector<Config>& out,
                         const Deadline& deadline) {
  ++stats_.calls;
  deadline_ = &deadline;
  setup(from, constraints);
  bool ok = true;
  // Nested calls left for the whole generation (step_call_budget; -1: no limit).
  long long step_left = params_.step_call_budget > 0 ? params_.step_call_budget : -1;
  for (const int i : order) {
    if (planned_[i] || stays_at_goal(i)) continue;
    subtree_budget_ = step_left < 0 ? params_.subtree_budget : std::min(params_.subtree_budget, step_left);
    const long long given = subtree_budget_;
    ++stats_.top_level_calls;
    if (!plan(i)) {
      ok = false;
      break;
    }
    if (step_left >= 0) step_left -= given - std::max(subtree_budget_, 0LL);
  }
  if (ok) {
    out.resize(horizon_);
    for (int t = 0; t < horizon_; ++t) {
      out[t].resize(n_);
      for (int i = 0; i < n_; ++i) out[t][i] = chosen_[i * horizon_ + t];
    }
  }
  teardown(constraints);
  paths_.trim();
  update_best_first_switch();
  if (!ok) ++stats_.failures;
  return ok;
}

// An unconstrained agent resting at its goal whose stay is free: plan(i)
// would rank staying first (distance 0, no move; the only such candidate) and
// take it, so it is reserved without ranking its candidates. Most agents of a
// run's long tail are such agents. False: plan(i) is needed.
bool Generator::stays_at_goal(int i) {
  const AgentState& at = (*from_)[i];
  if (has_fixed_[i] || at.speed != 0 || at != dist_->agent(i).goal()) return false;
  const std::span<const AgentState> stay = fallback(i);
  if (reservation_.collides(at, stay)) return false;
  std::copy(stay.begin(), stay.end(), chosen(i).begin());
  return commit(i);
}

bool Generator::step_is_free(const Config& from, const Config& to) {
  bool ok = true;
  for (int i = 0; i < n_ && ok; ++i) {
    const std::span<const AgentState> step(&to[i], 1);
    ok = !reservation_.collides(from[i], step, 1);
    if (ok) reservation_.reserve(i, from[i], step, 1);
  }
  reservation_.clear();
  return ok;
}

void Generator::rank_candidates(DistanceTable& table, const CandidateView& cands, std::uint64_t salt,
                                std::vector<std::uint64_t>& keys) {
  last_distance_.resize(cands.num_distinct_lasts());
  for (std::size_t j = 0; j < last_distance_.size(); ++j) {
    last_distance_[j] = table.get_index(cands.distinct_last_index(j));
  }
  for (std::size_t k = 0; k < cands.size(); ++k) {
    const std::uint64_t d = last_distance_[cands.last_of(k)];
    if (d == DistanceTable::kUnreachable) continue;
    const std::uint64_t tie = mix64(salt ^ k) & kTieMask;
    keys.push_back((d << (kMovesBits + kTieBits + kIndexBits)) |
                   (static_cast<std::uint64_t>(cands.moves(k)) << (kTieBits + kIndexBits)) | (tie << kIndexBits) |
                   k);
  }
}

bool Generator::plan(int i) {
  ++stats_.pibt_calls;
  if ((stats_.pibt_calls & 255) == 0 && deadline_->expired()) aborted_ = true;
  if (aborted_) return false;
  ++depth_;
  const bool ok = uses_best_first(i) ? plan_best_first(i) : plan_from_set(i);
  --depth_;
  return ok;
}

bool Generator::uses_best_first(int i) {
  if (best_first_off_) return false;
  return params_.best_first && params_.prune && params_.division_sort && dist_->agent(i).exact_everywhere() &&
         model_->is_valid_state((*from_)[i]);
}

bool Generator::plan_from_set(int i) {
  const CandidateView cands = paths_.get((*from_)[i]);
  const std::size_t memo = memo_.size();
  memo_.resize(memo + cands.num_nodes());
  const bool ok = params_.division_sort ? plan_division_sort(i, cands, memo) : plan_full_sort(i, cands, memo);
  memo_.resize(memo);
  return ok;
}

// Checks candidate k step by step against the reservations, sharing the
// verdict on common prefixes through the call's node memo.
// A node marked 1 has a free way from the start (a node is checked only
// after its parent was found free), so the walk up from the last node stops
// at the first marked one: candidates share their prefixes, and the parent
// chain is a chain of dependent loads (42% of this function at 4,000 agents).
bool Generator::path_is_free(int i, const CandidateView& cands, std::size_t k, std::size_t memo) {
  std::uint32_t* ids = chain_ids_.data();
  int t = horizon_;
  std::uint32_t at = cands.leaf(k);
  while (t > 0) {
    const std::uint8_t known = memo_[memo + at];
    if (known == 1) break;
    if (known != 0) return false;  // this step or one before it collides
    ids[--t] = at;
    at = cands.parent(at);
  }
  AgentState prev = t == 0 ? (*from_)[i] : cands.state(at);
  for (; t < horizon_; ++t) {
    const AgentState state = cands.state(ids[t]);
    const bool collides = reservation_.step_collides(t, prev, state);
    memo_[memo + ids[t]] = collides ? 2 : 1;
    if (collides) return false;
    prev = state;
  }
  return true;
}

// Marks the nodes of the candidate tree (parents first, depth-first) until a
// free last node shows that some candidate the call could take is free. A
// blocked step's subtree is marked blocked in one go and skipped
// (CandidateSet::subtree_end). With a constraint only its first state's tree
// is visited.
bool Generator::any_free_candidate(int i, const CandidateView& cands, std::size_t memo) {
  const auto nodes = static_cast<std::uint32_t>(cands.num_nodes());
  node_depth_.resize(nodes);
  for (std::uint32_t n = 0; n < nodes;) {
    const std::uint32_t parent = cands.parent(n);
    const bool root = parent == CandidateSet::kRoot;
    if (root && has_fixed_[i] && cands.state(n) != fixed_[i]) {
      n = cands.subtree_end(n);
      continue;
    }
    // Reached only through free parents: the parent's verdict is 1.
    const int depth = root ? 0 : node_depth_[parent] + 1;
    node_depth_[n] = depth;
    std::uint8_t& verdict = memo_[memo + n];
    if (verdict == 0) {
      const AgentState prev = root ? (*from_)[i] : cands.state(parent);
      verdict = reservation_.step_collides(depth, prev, cands.state(n)) ? 2 : 1;
    }
    if (verdict != 1) {
      // Below a blocked step nothing is checked yet (0) or all is blocked (3).
      const std::uint32_t end = cands.subtree_end(n);
      std::fill(memo_.begin() + static_cast<std::ptrdiff_t>(memo + n + 1),
                memo_.begin() + static_cast<std::ptrdiff_t>(memo + end), std::uint8_t{3});
      n = end;
      continue;
    }
    if (depth == horizon_ - 1) {
      if (!limits_pushes()) return true;
      // chosen(i) as scratch: i is not planned while its call runs.
      cands.path_to(n, chosen(i));
      if (resting_pushes(i, chosen(i)) <= params_.push_limit) return true;
    }
    ++n;
  }
  return false;
}

bool Generator::try_candidate(int i, const CandidateView& cands, std::uint64_t key, std::size_t memo) {
  const std::size_t k = key & kIndexMask;
  if (has_fixed_[i] && cands.first(k) != fixed_[i]) return false;
  if (!path_is_free(i, cands, k, memo)) return false;
  cands.path(k, chosen(i));
  if (limits_pushes() && resting_pushes(i, chosen(i)) > params_.push_limit) return false;
  return commit(i);
}

// Ranks every candidate with one full sort per call (no division sort).
bool Generator::plan_full_sort(int i, const CandidateView& cands, std::size_t memo) {
  DistanceTable& table = dist_->agent(i);
  const std::uint64_t salt = rng_();
  const std::size_t begin = keys_.size();
  rank_candidates(table, cands, salt, keys_);
  const std::size_t end = keys_.size();
  std::sort(keys_.begin() + static_cast<std::ptrdiff_t>(begin), keys_.end());
  bool ok = false;
  int rejected = 0;
  for (std::size_t q = begin; q < end && !ok && !aborted_; ++q) {
    ok = try_candidate(i, cands, keys_[q], memo);
    if (!ok && ++rejected == params_.free_pass_after && !any_free_candidate(i, cands, memo)) break;
  }
  keys_.resize(begin);
  return ok;
}

void Generator::refresh_ranking(int i, const CandidateView& cands) {
  Ranking& r = rankings_[i];
  const std::uint32_t start = model_->index((*from_)[i]);
  if (r.start == start) return;
  r.start = start;
  r.sorted = 0;
  r.keys.clear();
  DistanceTable& table = dist_->agent(i);
  rank_candidates(table, cands, rng_(), r.keys);
}

// Sorts the next K keys of the ranking (division sort).
void Generator::extend_ranking(Ranking& r) const {
  const auto begin = r.keys.begin() + static_cast<std::ptrdiff_t>(r.sorted);
  const std::size_t next = std::min(r.keys.size(), r.sorted + static_cast<std::size_t>(params_.sort_k));
  const auto mid = r.keys.begin() + static_cast<std::ptrdiff_t>(next);
  if (mid != r.keys.end()) std::nth_element(begin, mid, r.keys.end());
  std::sort(begin, mid);
  r.sorted = next;
}

bool Generator::plan_division_sort(int i, const CandidateView& cands, std::size_t memo) {
  refresh_ranking(i, cands);
  Ranking& r = rankings_[i];
  const auto group_of = [](std::uint64_t key) { return key >> (kTieBits + kIndexBits); };
  const std::uint64_t salt = rng_();
  int rejected = 0;
  for (std::size_t pos = 0; pos < r.keys.size();) {
    if (r.sorted <= pos) extend_ranking(r);
    // Complete the group (equal distance and moves) of keys[pos], then try it in a fresh random order.
    const std::uint64_t group = group_of(r.keys[pos]);
    while (r.sorted < r.keys.size() && group_of(r.keys[r.sorted - 1]) == group) extend_ranking(r);
    std::size_t end = pos + 1;
    while (end < r.sorted && group_of(r.keys[end]) == group) ++end;
    // Fisher-Yates one draw at a time: the group is shuffled only as far as
    // it is tried (usually its first candidate is taken).
    for (std::size_t q = pos; q < end; ++q) {
      if (q + 1 < end) std::swap(r.keys[q], r.keys[q + below(mix64(salt + q), end - q)]);
      if (try_candidate(i, cands, r.keys[q], memo)) return true;
      if (aborted_) return false;
      if (++rejected == params_.free_pass_after && !any_free_candidate(i, cands, memo)) return false;
    }
    pos = end;
  }
  return false;
}

// Reserves chosen(i) (checked collision-free), then lets the agents whose
// default paths it hits move away; undoes everything when one of them fails.
bool Generator::commit(int i) {
  const AgentState& start = (*from_)[i];
  const std::span<const AgentState> path = chosen(i);
  const std::size_t mark = reservation_.mark();
  const std::size_t stack = planned_stack_.size();
  reservation_.reserve(i, start, path);
  planned_[i] = 1;
  planned_stack_.push_back(i);
  if (inherit(i)) return true;
  reservation_.undo(mark);
  while (planned_stack_.size() > stack) {
    planned_[planned_stack_.back()] = 0;
    planned_stack_.pop_back();
  }
  return false;
}

// Calls visit(j) for each unplanned agent j != i that touches a cell swept by
// chosen(i) (once per step and cell) and whose default path the reservations
// block, checked when j is reached (earlier visits may have planned it or
// reserved more); stops at the first visit that returns false, and then
// returns false.
template <class Visit>
bool Generator::for_each_blocked(int i, Visit&& visit) {
  bool go_on = true;
  const auto pairs = static_cast<std::int32_t>(touch_pairs_.size());
  reservation_.for_each_cell((*from_)[i], chosen(i), [&](int c) {
    for (std::int32_t k = touch_head_[c] - 1; go_on && k >= 0 && k < pairs && touch_pairs_[k].first == c; ++k) {
      const int j = touch_pairs_[k].second;
      if (j == i || planned_[j]) continue;
      if (reservation_.collides((*from_)[j], fallback(j))) go_on = visit(j);
    }
  });
  return go_on;
}

// True when chosen(i), just reserved, pushes too much: the blocked agents,
// counted once per step and swept cell they touch, exceed push_limit. So a
// path that takes a resting agent's cell early and keeps it weighs more than
// one that takes it in its last step, and an agent that would have to clear
// several cells counts for each (measured better than a count of distinct
// agents: docs/decisions.md, "The push limit").
bool Generator::pushes_too_much(int i) {
  int weight = 0;
  for_each_blocked(i, [&](int) { return ++weight <= params_.push_limit; });
  return weight > params_.push_limit;
}

int Generator::resting_pushes(int i, std::span<const AgentState> path) const {
  int weight = 0;
  reservation_.for_each_cell((*from_)[i], path, [&](int c) {
    const int j = resting_at_[c] - 1;
    if (j >= 0 && j != i && !planned_[j] && weight <= params_.push_limit) ++weight;
  });
  return weight;
}

bool Generator::inherit(int i) {
  if (limits_pushes() && pushes_too_much(i)) return false;  // auto (-1) is none here
  return for_each_blocked(i, [&](int j) { return --subtree_budget_ >= 0 && plan(j); });
}

}  // namespace mawpf::pibt
