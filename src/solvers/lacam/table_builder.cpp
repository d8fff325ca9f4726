#include "solvers/lacam/table_builder.hpp"

#include <utility>

namespace mawpf::lacam {

TableBuilder::TableBuilder(const Instance& instance, std::vector<int> order,
                           const Deadline& deadline)
    : instance_(instance),
      states_(static_cast<std::size_t>(instance.num_agents())),
      tables_(static_cast<std::size_t>(instance.num_agents())) {
  thread_ = std::thread([this, order = std::move(order), deadline] { run(order, deadline); });
}

TableBuilder::~TableBuilder() { stop(); }

void TableBuilder::stop() {
  stop_.store(true, std::memory_order_relaxed);
  if (thread_.joinable()) thread_.join();
}

void TableBuilder::run(const std::vector<int>& order, Deadline until) {
  for (int i : order) {
    if (stop_.load(std::memory_order_relaxed) || until.expired()) break;
    int expected = kFree;
    if (!states_[i].compare_exchange_strong(expected, kBuilding, std::memory_order_acq_rel)) continue;
    try {
      auto table = std::make_shared<DistanceTable>(*instance_.model, instance_.goals[i]);
      bool done = false;
      // In slices of a millisecond, so that stop() is answered as soon.
      while (!done && !stop_.load(std::memory_order_relaxed) && !until.expired()) {
        done = table->complete_within(until.sooner(1));
      }
      if (!done) {
        release(i, kFree);  // the caller builds it after all
        break;
      }
      tables_[i] = std::move(table);
      built_.fetch_add(1, std::memory_order_relaxed);
      release(i, kDone);
    } catch (...) {  // std::bad_alloc: the caller builds its own tables
      release(i, kFree);
      break;
    }
  }
}

std::shared_ptr<DistanceTable> TableBuilder::take(int agent) {
  std::atomic<int>& state = states_[agent];
  for (;;) {
    int expected = kFree;
    if (state.compare_exchange_strong(expected, kTakenByCaller, std::memory_order_acq_rel)) {
      return nullptr;
    }
    if (expected == kDone) return tables_[agent];
    if (expected == kTakenByCaller) return nullptr;
    // kBuilding: a few ms at most; sleeps until release() (spinning on
    // sched_yield cost the refiner about a tenth of its time, perf).
    state.wait(kBuilding, std::memory_order_acquire);
  }
}

void TableBuilder::release(int agent, State state) {
  states_[agent].store(state, std::memory_order_release);
  states_[agent].notify_all();
}

}  // namespace mawpf::lacam
