#pragma once
// The one shuffle of the project. std::shuffle's algorithm is unspecified, so
// the same seed would give different orders with different standard
// libraries; this Fisher-Yates takes the raw generator output (rng() % i), so
// a seed gives the same permutation everywhere.
#include <cstdint>
#include <iterator>
#include <random>

namespace mawpf {

template <class RandomIt>
void portable_shuffle(RandomIt first, RandomIt last, std::mt19937_64& rng) {
  for (auto i = std::distance(first, last); i > 1; --i) {
    std::iter_swap(first + (i - 1), first + static_cast<decltype(i)>(rng() % static_cast<std::uint64_t>(i)));
  }
}

template <class Container>
void portable_shuffle(Container& items, std::mt19937_64& rng) {
  portable_shuffle(std::begin(items), std::end(items), rng);
}

}  // namespace mawpf
