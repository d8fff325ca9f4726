#pragma once
// The refiner's exact distance tables built on the second core
// (LacamParams::refine_table_builder): where the run's tables are capped (a
// large fleet, no second refiner), the refiner needs exact tables of its own,
// and building all of them first took 1.3-2.3 s on two threads at 400 agents
// on warehouse-20-40-10-2-2. Instead the refiner starts at once, and a thread
// builds complete tables one agent after another, most delayed first. The
// refiner takes a finished table as it is (complete tables are never written
// again, so both threads may read it); for an agent the builder has not
// reached it builds a lazy table of its own, and the builder skips that agent.
#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include "mawpf/model/instance.hpp"
#include "mawpf/search/distance_table.hpp"
#include "mawpf/util/deadline.hpp"

namespace mawpf::lacam {

class TableBuilder {
 public:
  // Builds the tables of `order`'s agents in that order until `deadline`.
  TableBuilder(const Instance& instance, std::vector<int> order, const Deadline& deadline);
  ~TableBuilder();  // stops and joins (within about a millisecond)
  TableBuilder(const TableBuilder&) = delete;
  TableBuilder& operator=(const TableBuilder&) = delete;

  // On the refiner's thread: agent i's complete table, waiting while the
  // builder is on it; null when the builder has not started it (it never
  // will: the caller builds its own).
  std::shared_ptr<DistanceTable> take(int agent);
  void stop();  // joins; the tables built so far stay
  // take(agent) would return a complete table at once.
  bool ready(int agent) const {
    return states_[agent].load(std::memory_order_acquire) == kDone;
  }
  int built() const { return built_.load(std::memory_order_relaxed); }

 private:
  enum State : int { kFree = 0, kBuilding = 1, kTakenByCaller = 2, kDone = 3 };
  void run(const std::vector<int>& order, Deadline until);
  void release(int agent, State state);  // ends kBuilding, waking a waiting take()

  const Instance& instance_;
  std::vector<std::atomic<int>> states_;
  std::vector<std::shared_ptr<DistanceTable>> tables_;  // written before kDone (release)
  std::atomic<bool> stop_{false};
  std::atomic<int> built_{0};
  std::thread thread_;
};

}  // namespace mawpf::lacam
