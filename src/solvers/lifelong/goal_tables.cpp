#include "solvers/lifelong/goal_tables.hpp"

#include <algorithm>

namespace mawpf::lifelong {

namespace {
// Evicted tables kept for reuse at most (more are freed).
constexpr std::size_t kMaxSpares = 64;
}  // namespace

GoalTables::GoalTables(const MotionModel& model, std::size_t idle_budget_bytes, bool worker, int exact_radius)
    : model_(&model), idle_budget_(idle_budget_bytes), radius_(exact_radius) {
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
    std::shared_ptr<DistanceTable> table;
    {
      std::unique_lock lock(mutex_);
      if (!wake_.wait(lock, stop, [&] { return !pending_.empty(); })) return;
      cell = pending_.front();
      pending_.pop_front();
      in_progress_ = cell;
      table = take_spare_locked();
      if (table) ++worker_reused_;
    }
    if (table) {
      table->reset(goal(cell));
    } else {
      table = std::make_shared<DistanceTable>(*model_, goal(cell));
    }
    table->complete();
    {
      std::lock_guard lock(mutex_);
      built_.emplace_back(cell, std::move(table));
      in_progress_ = -1;
    }
    done_.notify_all();
  }
}

std::shared_ptr<DistanceTable> GoalTables::take_spare_locked() {
  if (spare_.empty()) return nullptr;
  auto table = std::move(spare_.back());
  spare_.pop_back();
  return table;
}

void GoalTables::collect_built() {
  std::vector<std::pair<int, std::shared_ptr<DistanceTable>>> built;
  {
    std::lock_guard lock(mutex_);
    built.swap(built_);
    for (const auto& [cell, table] : built) building_.erase(cell);
    stats_.reused += worker_reused_;
    worker_reused_ = 0;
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
  auto it = entries_.find(cell);
  if (it == entries_.end() && worker_.joinable()) {
    // Not built yet: take it off the worker's queue, or wait for the build
    // the worker is in the middle of, so that no cell is built twice.
    // A cell in building_ may also be neither queued nor in progress: built,
    // waiting in built_ for collect_built() below.
    std::unique_lock lock(mutex_);
    if (in_progress_ == cell) {
      ++stats_.waited;
      done_.wait(lock, [&] { return in_progress_ != cell; });
    } else if (const auto queued = std::find(pending_.begin(), pending_.end(), cell); queued != pending_.end()) {
      pending_.erase(queued);
      building_.erase(cell);
    }
    lock.unlock();
    collect_built();
    it = entries_.find(cell);
  }
  if (it != entries_.end()) {
    Entry& e = it->second;
    ++(e.from_worker ? stats_.ready : stats_.cached);
    e.from_worker = false;  // counted once as built ahead
    lru_.splice(lru_.begin(), lru_, e.lru);
    return e.table;
  }
  auto table = make_table(cell);
  insert(cell, table, false);
  return table;
}

// A lazily expanded table to `cell`, in an evicted table's memory if any.
std::shared_ptr<DistanceTable> GoalTables::make_table(int cell) {
  std::shared_ptr<DistanceTable> table;
  {
    std::lock_guard lock(mutex_);
    table = take_spare_locked();
  }
  if (!table) return std::make_shared<DistanceTable>(*model_, goal(cell));
  table->reset(goal(cell));
  ++stats_.reused;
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
    {
      std::lock_guard lock(mutex_);
      if (spare_.size() < kMaxSpares) spare_.push_back(std::move(found->second.table));
    }
    entries_.erase(found);
    it = lru_.erase(it);
    ++stats_.evicted;
  }
}

}  // namespace mawpf::lifelong
