#include "solvers/lacam/second_refiner.hpp"

#include <utility>

#include "solvers/lacam/portfolio.hpp"

namespace mawpf::lacam {

bool second_refiner_applies(const Instance& instance, const SolveOptions& options) {
  return options.params.lacam.parallel_refine && second_thread_allowed(instance, options);
}

SecondRefiner::SecondRefiner(const Instance& instance, const LacamParams& params,
                             std::uint64_t seed, std::vector<int> distances, ChangeLog* log)
    : instance_(instance),
      params_(params),
      seed_(seed),
      distances_(std::move(distances)),
      log_(log) {}

SecondRefiner::~SecondRefiner() { join(); }

void SecondRefiner::adopt(std::vector<Config> plan) { pending_ = std::move(plan); }

void SecondRefiner::start(const Deadline& epoch_end) {
  join();
  if (error_) return;
  thread_ = std::thread([this, epoch_end] {
    try {
      epoch(epoch_end);
    } catch (...) {
      error_ = std::current_exception();
    }
  });
}

void SecondRefiner::join() {
  if (thread_.joinable()) thread_.join();
}

void SecondRefiner::epoch(const Deadline& epoch_end) {
  if (!refiner_) {
    if (!tables_) tables_.emplace(instance_, 0);
    if (!params_.refine_lazy_tables) {
      tables_->warm_up(1, epoch_end);   // resumes where an earlier epoch stopped
      if (epoch_end.expired()) return;  // the refiner would read unfinished tables
    }
    refiner_.emplace(instance_, *tables_, params_, seed_, &distances_);
    if (log_ != nullptr) {
      refiner_->share(log_, 1);
      refiner_->set_seed_parity(1);
    }
  }
  if (!pending_.empty()) {
    refiner_->load(pending_);
    pending_.clear();
  }
  while (!epoch_end.expired() && !refiner_->optimal()) refiner_->step(epoch_end);
}

}  // namespace mawpf::lacam
