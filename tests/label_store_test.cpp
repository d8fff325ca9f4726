#include "mawpf/search/label_store.hpp"

#include <gtest/gtest.h>

#include <map>
#include <random>

namespace mawpf {
namespace {

// Labels read back exactly wherever they land: in a cell's base range, far
// above it, below it, and again after an overflowed slot comes back in range.
TEST(LabelStore, LabelsReadBackExactlyInsideAndOutsideACellsRange) {
  for (int per_cell : {16, 24}) {  // a power of two (shift) and not (division)
    LabelStore labels;
    labels.allocate(4 * static_cast<std::size_t>(per_cell), per_cell);
    const std::size_t c1 = static_cast<std::size_t>(per_cell);  // first slot of cell 1
    EXPECT_FALSE(labels.reached(c1));
    EXPECT_EQ(labels.get(c1), 0);
    labels.set(c1, 1000);  // sets the cell's base to 1000 - slack
    labels.set(c1 + 1, 1010);
    labels.set(c1 + 2, 1000 + 254);  // beyond the byte: the side map
    labels.set(
        c1 + 3,
        1000 - LabelStore::kDefaultSlack);  // just below the base (slack below the first): the map
    EXPECT_EQ(labels.get(c1), 1000);
    EXPECT_EQ(labels.get(c1 + 1), 1010);
    EXPECT_EQ(labels.get(c1 + 2), 1254);
    EXPECT_EQ(labels.get(c1 + 3), 1000 - LabelStore::kDefaultSlack);
    EXPECT_EQ(labels.overflowed(), 2u);
    labels.set(c1 + 2, 1005);  // a guided search relabels it lower: back in the byte
    EXPECT_EQ(labels.get(c1 + 2), 1005);
    EXPECT_EQ(labels.overflowed(), 1u);
    labels.set(0, 3);  // small labels: base 0
    EXPECT_EQ(labels.get(0), 3);
    EXPECT_EQ(labels.get(0, 0), 3);
    labels.clear_cell(1);
    for (std::size_t at = c1; at < 2 * c1; ++at) EXPECT_FALSE(labels.reached(at));
    EXPECT_EQ(labels.overflowed(), 0u);
    EXPECT_EQ(labels.get(0), 3);  // other cells keep theirs
    labels.clear();
    EXPECT_FALSE(labels.reached(0));
  }
}

// Random writes and rewrites with a small slack against a plain map.
TEST(LabelStore, RandomRewritesMatchAPlainMap) {
  for (int slack : {0, 5, LabelStore::kDefaultSlack, LabelStore::kGuidedSlack, 253}) {
    LabelStore labels;
    constexpr int kPerCell = 16;
    labels.allocate(64 * kPerCell, kPerCell);
    labels.set_slack(slack);
    std::map<std::size_t, std::uint16_t> expected;
    std::mt19937_64 rng(static_cast<std::uint64_t>(slack) + 7);
    for (int k = 0; k < 20'000; ++k) {
      const std::size_t at = rng() % labels.size();
      const auto label = static_cast<std::uint16_t>(1 + rng() % 2000);
      labels.set(at, label);
      expected[at] = label;
    }
    for (std::size_t at = 0; at < labels.size(); ++at) {
      const auto it = expected.find(at);
      ASSERT_EQ(labels.reached(at), it != expected.end()) << at;
      if (it != expected.end()) {
        ASSERT_EQ(labels.get(at), it->second) << "slot " << at << " slack " << slack;
      }
    }
  }
}

}  // namespace
}  // namespace mawpf
