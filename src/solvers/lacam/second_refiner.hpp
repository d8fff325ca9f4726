#pragma once
// A second refiner on the second core (LacamParams::parallel_refine): while
// the anytime loop refines (and runs LaCAM*) on the calling thread, another
// Refiner with its own seed and its own exact tables refines a copy of the
// plan on a thread of its own, in epochs of LacamParams::refine_epoch_ms.
// Between epochs the two compare: the worse one takes the better one's plan
// (so both search around the best plan known, from different random
// neighbourhoods), or, with a shared log, both refine one plan and the
// epochs only pace the second one (anytime.cpp). Only bounded by time: which iterations fit in an epoch
// depends on timing, so iteration-bounded runs stay single-threaded and
// reproducible.
#include <cstdint>
#include <exception>
#include <optional>
#include <thread>
#include <vector>

#include "mawpf/search/distance_table.hpp"
#include "mawpf/solvers/solver.hpp"
#include "solvers/lacam/refiner.hpp"

namespace mawpf::lacam {

// Whether the anytime loop gets a second refiner: LacamParams::parallel_refine
// and second_thread_allowed() (portfolio.hpp).
bool second_refiner_applies(const Instance& instance, const SolveOptions& options);

class SecondRefiner {
 public:
  // With a `log` (LacamParams::refine_shared), the refiner shares the plan
  // through it as reader 1 and seeds the odd-numbered agents first; adopt()
  // then only gives the plan the log starts from.
  // `distances`: c*_i (as Refiner's); with LacamParams::refine_lazy_tables
  // its tables are searched as it needs them, else all before its first step.
  SecondRefiner(const Instance& instance, const LacamParams& params, std::uint64_t seed,
                std::vector<int> distances, ChangeLog* log = nullptr);
  ~SecondRefiner();  // joins a running epoch
  SecondRefiner(const SecondRefiner&) = delete;
  SecondRefiner& operator=(const SecondRefiner&) = delete;

  // Refines on its thread until `epoch_end`; the first epoch builds the tables
  // and the refiner, and loads `plan` (Q_0..Q_k), as does any epoch after adopt().
  void start(const Deadline& epoch_end);
  void join();  // waits for the epoch (a no-op when none runs)

  // Between epochs only:
  bool ready() const { return refiner_.has_value(); }  // the first epoch got that far
  long long soc() const { return refiner_->soc(); }
  std::vector<Config> plan() const { return refiner_->plan(); }
  // The next epoch starts from `plan` (the other refiner's better one).
  void adopt(std::vector<Config> plan);
  const Refiner* refiner() const { return ready() ? &*refiner_ : nullptr; }
  bool failed() const { return static_cast<bool>(error_); }

 private:
  void epoch(const Deadline& epoch_end);

  const Instance& instance_;
  const LacamParams params_;
  const std::uint64_t seed_;
  const std::vector<int> distances_;
  ChangeLog* const log_;  // not owned
  std::optional<DistanceTables> tables_;
  std::optional<Refiner> refiner_;
  std::vector<Config> pending_;  // a plan to load at the next epoch's start
  std::thread thread_;
  std::exception_ptr error_;  // an epoch's exception (std::bad_alloc): no more epochs
};

}  // namespace mawpf::lacam
