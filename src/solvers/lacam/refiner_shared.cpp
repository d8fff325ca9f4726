// The refiner's side of the shared plan (change_log.hpp): applying the other
// refiner's changes, publishing its own, and keeping the best plan right
// across both.
#include <algorithm>

#include "mawpf/solvers/solver.hpp"
#include "solvers/lacam/refiner.hpp"
#include "solvers/solver_setup.hpp"

namespace mawpf::lacam {

void Refiner::share(ChangeLog* log, int reader) {
  log_ = log;
  reader_ = reader;
}

void Refiner::note_soc() {
  if (soc_ <= best_soc_) {
    best_soc_ = soc_;
    at_best_ = true;
    best_paths_.clear();
  }
}

// Gives `agents` the new `paths` (whatever they cost), keeping the best plan
// aside first when this makes the current one worse.
void Refiner::apply_change(const std::vector<int>& agents, const std::vector<Path>& paths) {
  long long delta = 0;
  for (std::size_t k = 0; k < agents.size(); ++k) {
    delta += path_cost(paths[k]) - costs_[agents[k]];
  }
  if (delta > 0 && at_best_) {
    best_paths_ = pool_.paths();
    at_best_ = false;
  }
  for (std::size_t k = 0; k < agents.size(); ++k) {
    const int a = agents[k];
    if (pool_.has_path(a)) table_.remove_path(a, pool_.take_path(a));
    commit(a, paths[k]);
    costs_[a] = path_cost(pool_.path(a));
  }
  soc_ += delta;
  if (delta > 0) optimal_ = false;
  note_soc();
}

void Refiner::catch_up() {
  log_->catch_up(reader_, [this](const PlanChange& change) {
    apply_change(change.agents, change.paths);
    ++synced_changes_;
  });
}

// Whether `paths` fit in place of the current paths of `agents` (each against
// everyone else's and the ones placed before it); the plan stays as it is.
bool Refiner::fits_instead(const std::vector<int>& agents, const std::vector<Path>& paths) {
  for (int a : agents) table_.remove_path(a, pool_.path(a));
  std::size_t placed = 0;
  for (; placed < agents.size() && table_.path_fits(agents[placed], paths[placed]); ++placed) {
    table_.reserve_path(agents[placed], paths[placed]);
  }
  const bool fits = placed == agents.size();
  for (std::size_t k = 0; k < placed; ++k) table_.remove_path(agents[k], paths[k]);
  for (int a : agents) table_.reserve_path(a, pool_.path(a));
  return fits;
}

// After an accepted iteration (`agents` had `old_paths`, now have new ones):
// appends the change to the log. When the other refiner appended changes
// since this one last looked, the iteration is undone, those are applied, and
// the new paths are put back only when no change of theirs touched the same
// agents and the paths still fit; else the plan stays the log's (false).
bool Refiner::publish(const std::vector<int>& agents, const std::vector<Path>& old_paths) {
  PlanChange mine{agents, {}};
  for (int a : agents) mine.paths.push_back(pool_.path(a));
  bool undone = false, touched = false;
  const ChangeLog::Visit visit = [&](const PlanChange& change) {
    if (!undone) {
      apply_change(agents, old_paths);
      undone = true;
    }
    for (int a : change.agents) {
      touched = touched || std::find(agents.begin(), agents.end(), a) != agents.end();
    }
    apply_change(change.agents, change.paths);
    ++synced_changes_;
  };
  const auto still_fits = [&] {
    if (!undone) return true;
    if (touched || !fits_instead(agents, mine.paths)) return false;
    apply_change(agents, mine.paths);
    return true;
  };
  // still_fits reads `mine` before the log moves it in.
  return log_->publish(reader_, visit, still_fits, std::move(mine));
}

void Refiner::replace_plan(const std::vector<Config>& plan) {
  if (log_ == nullptr) {
    load(plan);
    return;
  }
  const std::vector<int> costs = agent_costs(plan, instance_.goals);
  PlanChange all;
  for (int i = 0; i < n_; ++i) {
    all.agents.push_back(i);
    all.paths.push_back(path_of(plan, i, costs[i]));
  }
  const ChangeLog::Visit visit = [this](const PlanChange& change) {
    apply_change(change.agents, change.paths);
  };
  log_->publish(reader_, visit, [&] { apply_change(all.agents, all.paths); return true; },
                std::move(all));
  best_soc_ = soc_;  // as load(): the new plan is the best one
  at_best_ = true;
  best_paths_.clear();
}

}  // namespace mawpf::lacam
