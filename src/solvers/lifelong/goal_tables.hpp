#pragma once
// Distance tables to lifelong task cells (SPEC 8: a task is a cell, reached
// at rest with any heading), one per cell, shared by every agent heading
// there, kept in an LRU cache of bounded size. Tables of upcoming tasks can
// be built ahead on a worker thread, so that a new task rarely costs its
// backward search inside a planning step.
//
// Threads: every method is called by the planning thread. The worker builds
// tables from the (read-only) motion model, in memory it takes from the pool
// of evicted tables (or fresh), and hands each one over, complete, through a
// mutex-guarded list; it never touches a table the planner can see. A cell
// is built once: the planner takes a cell the worker has not started off its
// queue, and waits for a cell the worker is building (the rest of that
// build costs less than a new one).
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <list>
#include <memory>
#include <mutex>
#include <span>
#include <thread>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "mawpf/search/distance_table.hpp"

namespace mawpf::lifelong {

struct GoalTableStats {
  long long requests = 0;    // get() calls
  long long ready = 0;       // ... answered with a table built ahead by the worker
  long long cached = 0;      // ... answered with a table the planner had used before
  long long built_ahead = 0; // tables the worker finished
  long long evicted = 0;     // idle tables dropped by the LRU bound
  long long reused = 0;      // new tables made in the memory of evicted ones (either thread)
  long long waited = 0;      // get() calls that waited for the worker's build of the cell
  std::size_t peak_bytes = 0;
};

class GoalTables {
 public:
  // `model` is not owned and must outlive this object. Idle tables (no agent
  // heading to the cell) are kept while their total stays within
  // `idle_budget_bytes`; tables in use are never dropped. `worker` starts the
  // build-ahead thread.
  // `exact_radius`: see DistanceTable::AtRestIn.
  GoalTables(const MotionModel& model, std::size_t idle_budget_bytes, bool worker, int exact_radius);
  ~GoalTables();
  GoalTables(const GoalTables&) = delete;
  GoalTables& operator=(const GoalTables&) = delete;

  // The table to `cell`: the cached one, else a new lazily expanded table.
  std::shared_ptr<DistanceTable> get(int cell);
  // Replaces the worker's queue by `cells` (soonest first), minus cells that
  // are cached or being built. No effect without a worker.
  void prefetch(std::span<const int> cells);
  // Drops least recently used idle tables beyond the budget.
  void trim();
  const GoalTableStats& stats() const { return stats_; }
  int exact_radius() const { return radius_; }

 private:
  struct Entry {
    std::shared_ptr<DistanceTable> table;
    std::list<int>::iterator lru;  // position in lru_ (front: most recent)
    bool from_worker = false;
  };
  void collect_built();
  // Called with mutex_ held: an evicted table's memory, or null.
  std::shared_ptr<DistanceTable> take_spare_locked();
  std::shared_ptr<DistanceTable> make_table(int cell);
  void insert(int cell, std::shared_ptr<DistanceTable> table, bool from_worker);
  void work(std::stop_token stop);

  DistanceTable::AtRestIn goal(int cell) const { return {cell, radius_}; }

  const MotionModel* model_;
  std::size_t idle_budget_;
  int radius_;
  GoalTableStats stats_;
  std::unordered_map<int, Entry> entries_;
  std::list<int> lru_;
  // Shared with the worker (guarded by mutex_).
  std::mutex mutex_;
  std::condition_variable_any wake_;
  std::condition_variable done_;  // the worker finished a table
  std::deque<int> pending_;
  std::unordered_set<int> building_;  // pending or in progress
  int in_progress_ = -1;              // the cell the worker builds now
  long long worker_reused_ = 0;
  // Evicted tables kept for reuse by the next new cell (either thread):
  // refilling warm memory costs a fraction of fresh pages (page faults
  // dominated on the benchmark VM).
  std::vector<std::shared_ptr<DistanceTable>> spare_;
  std::vector<std::pair<int, std::shared_ptr<DistanceTable>>> built_;
  std::jthread worker_;  // last member: joined before the state above is destroyed
};

}  // namespace mawpf::lifelong
