#include "solvers/lifelong/goal_tables.hpp"

namespace mawpf::lifelong {

namespace {
// Evicted tables kept for reuse at most (more are freed).
constexpr std::size_t kMaxSpares = 64;
}  // namespace

GoalTables::GoalTables(const MotionModel& model, std::size_t idle_budget_bytes, bool worker)
    : model_(&model), idle_budget_(idle_budget_bytes) {
  if (worker) worker_ = std::jthread([this](std::stop_token stop) { work(stop); });
}

GoalTables::~GoalTables() {
  if (worker_.joinable()) {
    worker_.request_stop();
    wake_.notify_all();
    worker_.join();
  }
}

void GoalTables::work(std::stop_token stop) {
  while (true) {
    int cell = -1;
    {
      std::unique_lock lock(mutex_);
      if (!wake_.wait(lock, stop, [&] { return !pending_.empty(); })) return;
      cell = pending_.front();
      pending_.pop_front();
    }
    auto table = std::make_shared<DistanceTable>(*model_, DistanceTable::AtRestIn{cell});
    table->complete();
    std::lock_guard lock(mutex_);
    built_.emplace_back(cell, std::move(table));
  }
}

void GoalTables::collect_built() {
  std::vector<std::pair<int, std::shared_ptr<DistanceTable>>> built;
  {
    std::lock_guard lock(mutex_);
    built.swap(built_);
    for (const auto& [cell, table] : built) building_.erase(cell);
  }
  for (auto& [cell, table] : built) {
    ++stats_.built_ahead;
    // A lazy table the planner made meanwhile stays: agents may use it already.
    if (!entries_.count(cell)) insert(cell, std::move(table), true);
  }
}

void GoalTables::insert(int cell, std::shared_ptr<DistanceTable> table, bool from_worker) {
  lru_.push_front(cell);
  entries_[cell] = Entry{std::move(table), lru_.begin(), from_worker};
}

std::shared_ptr<DistanceTable> GoalTables::get(int cell) {
  collect_built();
  ++stats_.requests;
  if (auto it = entries_.find(cell); it != entries_.end()) {
    Entry& e = it->second;
    ++(e.from_worker ? stats_.ready : stats_.cached);
    e.from_worker = false;  // counted once as built ahead
    lru_.splice(lru_.begin(), lru_, e.lru);
    return e.table;
  }
  std::shared_ptr<DistanceTable> table;
  if (!spare_.empty()) {
    table = std::move(spare_.back());
    spare_.pop_back();
    table->reset(DistanceTable::AtRestIn{cell});
    ++stats_.reused;
  } else {
    table = std::make_shared<DistanceTable>(*model_, DistanceTable::AtRestIn{cell});
  }
  insert(cell, table, false);
  return table;
}

void GoalTables::prefetch(std::span<const int> cells) {
  if (!worker_.joinable()) return;
  collect_built();
  {
    std::lock_guard lock(mutex_);
    for (int c : pending_) building_.erase(c);
    pending_.clear();
    for (int c : cells) {
      if (entries_.count(c) || building_.count(c)) continue;
      pending_.push_back(c);
      building_.insert(c);
    }
  }
  wake_.notify_one();
}

void GoalTables::trim() {
  std::size_t idle = 0, total = 0;
  for (const auto& [cell, e] : entries_) {
    total += e.table->bytes();
    if (e.table.use_count() == 1) idle += e.table->bytes();
  }
  stats_.peak_bytes = std::max(stats_.peak_bytes, total);
  // From the least recently used end; tables in use are skipped, not dropped.
  for (auto it = lru_.end(); idle > idle_budget_ && it != lru_.begin();) {
    --it;
    const auto found = entries_.find(*it);
    if (found->second.table.use_count() != 1) continue;
    idle -= found->second.table->bytes();
    if (spare_.size() < kMaxSpares) spare_.push_back(std::move(found->second.table));
    entries_.erase(found);
    it = lru_.erase(it);
    ++stats_.evicted;
  }
}

}  // namespace mawpf::lifelong
