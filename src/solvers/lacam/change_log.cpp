#include "solvers/lacam/change_log.hpp"

#include <algorithm>
#include <utility>

namespace mawpf::lacam {

void ChangeLog::visit_new(int reader, const Visit& visit) {
  std::size_t& cursor = cursors_[static_cast<std::size_t>(reader)];
  for (; cursor < base_ + changes_.size(); ++cursor) visit(changes_[cursor - base_]);
}

void ChangeLog::trim() {
  const std::size_t seen_by_all = *std::min_element(cursors_.begin(), cursors_.end());
  while (base_ < seen_by_all) {
    changes_.pop_front();
    ++base_;
  }
}

void ChangeLog::catch_up(int reader, const Visit& visit) {
  const std::lock_guard<std::mutex> lock(mutex_);
  visit_new(reader, visit);
  trim();
}

bool ChangeLog::publish(int reader, const Visit& visit, const std::function<bool()>& still_fits,
                        PlanChange&& change) {
  const std::lock_guard<std::mutex> lock(mutex_);
  visit_new(reader, visit);
  if (!still_fits()) {
    trim();
    return false;
  }
  changes_.push_back(std::move(change));
  ++cursors_[static_cast<std::size_t>(reader)];  // its own change: applied already
  trim();
  return true;
}

std::size_t ChangeLog::size() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return base_ + changes_.size();
}

}  // namespace mawpf::lacam
