#pragma once
// Insert-only open-addressing map (linear probing) from 64-bit search keys to
// small values, for the seen sets of the two space-time A* searches (PP's
// hard one, LNS2's soft one). They make one lookup per generated node, so
// std::unordered_map's node allocations dominated their run time; here key
// and value share one slot, one cache line per probe on big searches.
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "mawpf/util/hash.hpp"

namespace mawpf {

template <class Value>
class FlatHashMap {
 public:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // the one key that cannot be stored

  FlatHashMap() : slots_(kInitialCapacity) {}

  // The entry for `key`, inserted with `value` if absent; second = inserted.
  std::pair<Value*, bool> try_emplace(std::uint64_t key, Value value) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    std::size_t i = home(key);
    while (slots_[i].key != kEmpty) {
      if (slots_[i].key == key) return {&slots_[i].value, false};
      i = (i + 1) & (slots_.size() - 1);
    }
    slots_[i] = Slot{key, value};
    ++size_;
    return {&slots_[i].value, true};
  }
  // The entry of a key that is present.
  Value& at(std::uint64_t key) {
    std::size_t i = home(key);
    while (slots_[i].key != key) i = (i + 1) & (slots_.size() - 1);
    return slots_[i].value;
  }
  // True when `more` insertions may trigger a rehash (costly on big searches).
  bool grows_within(std::size_t more) const { return 2 * (size_ + more) > slots_.size(); }
  std::size_t size() const { return size_; }

 private:
  static constexpr std::size_t kInitialCapacity = 1024;  // a power of two
  struct Slot {
    std::uint64_t key = kEmpty;
    Value value{};
  };

  std::size_t home(std::uint64_t key) const { return static_cast<std::size_t>(mix64(key)) & (slots_.size() - 1); }
  void grow() {
    std::vector<Slot> old(slots_.size() * 2);
    old.swap(slots_);
    size_ = 0;
    for (const Slot& s : old) {
      if (s.key != kEmpty) try_emplace(s.key, s.value);
    }
  }

  std::vector<Slot> slots_;
  std::size_t size_ = 0;
};

}  // namespace mawpf
