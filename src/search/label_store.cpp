#include "mawpf/search/label_store.hpp"

#include <algorithm>
#include <new>

namespace mawpf {

void LabelStore::allocate(std::size_t slots, int per_cell) {
  size_ = slots;
  per_cell_ = static_cast<std::size_t>(std::max(per_cell, 1));
  shift_ = -1;
  for (int s = 0; s < 32; ++s) {
    if ((std::size_t{1} << s) == per_cell_) shift_ = s;
  }
  slack_ = kDefaultSlack;
  const std::size_t cells = (slots + per_cell_ - 1) / per_cell_;
  offset_.reset(static_cast<std::uint8_t*>(std::calloc(std::max<std::size_t>(slots, 1), 1)));
  base_.reset(static_cast<std::uint16_t*>(
      std::calloc(std::max<std::size_t>(cells, 1), sizeof(std::uint16_t))));
  if (!offset_ || !base_) throw std::bad_alloc();
  overflow_.clear();
}

void LabelStore::clear() {
  std::fill_n(offset_.get(), size_, std::uint8_t{0});
  std::fill_n(base_.get(), (size_ + per_cell_ - 1) / per_cell_, std::uint16_t{0});
  overflow_.clear();
}

void LabelStore::clear_cell(std::size_t cell) {
  const std::size_t begin = cell * per_cell_;
  for (std::size_t at = begin; at < begin + per_cell_; ++at) {
    if (offset_[at] == kOverflow) overflow_.erase(at);
    offset_[at] = 0;
  }
  base_[cell] = 0;
}

std::size_t LabelStore::bytes() const {
  // A map entry: key, value and about two pointers of node and bucket.
  constexpr std::size_t kEntry = sizeof(std::size_t) + sizeof(std::uint16_t) + 2 * sizeof(void*);
  return size_ + (size_ + per_cell_ - 1) / per_cell_ * sizeof(std::uint16_t) +
         overflow_.size() * kEntry;
}

}  // namespace mawpf
