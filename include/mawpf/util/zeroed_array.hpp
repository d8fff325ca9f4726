#pragma once
// A fixed-size array of a trivial type whose elements all start as zero,
// allocated with calloc. Why: calloc of a large block maps the kernel's zero
// pages, so a per-cell array costs nothing until the search writes to it,
// whereas std::vector<int>(n, -1) writes every element before the solver's
// first deadline check (48 MB for PIBT's horizon reservation at L = 6 on a
// 1,024 x 1,024 map: about 60 ms of memset and page faults there). Callers
// store values shifted so that zero means "none" (agent + 1, step + 1).
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <type_traits>

namespace mawpf {

template <typename T>
class ZeroedArray {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>,
                "ZeroedArray holds plain values only");

 public:
  ZeroedArray() = default;
  explicit ZeroedArray(std::size_t size)
      : data_(static_cast<T*>(std::calloc(size == 0 ? 1 : size, sizeof(T)))), size_(size) {
    if (!data_) throw std::bad_alloc();
  }

  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  std::size_t size() const { return size_; }
  // Back to all zeros (writes every element: O(size)).
  void fill_zero() {
    if (size_ > 0) std::memset(static_cast<void*>(data_.get()), 0, size_ * sizeof(T));
  }

 private:
  struct FreeDeleter {
    void operator()(T* p) const { std::free(p); }
  };
  std::unique_ptr<T[], FreeDeleter> data_;
  std::size_t size_ = 0;
};

}  // namespace mawpf
