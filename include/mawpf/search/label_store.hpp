#pragma once
// The labels of a table's backward search (DistanceTable), one byte per
// state: label = distance + 1, 0 = not reached yet.
//
// States come in cells of `per_cell` consecutive slots, and the distances of
// one cell's states lie close together (they differ by rotations and braking,
// a few steps). So each cell keeps a 16-bit base, set by the first label
// written in it, and each state the offset from that base. An offset outside
// [1, 254] (a cell whose labels spread wider, or a guided search relabelling a
// state far below the cell's first label) is kept exactly in a side map.
// 1 byte per state plus 2 per cell (1.125 bytes per state at Vmax = 2,
// Trot = 2) instead of 2: the labels are most of a table, and on the
// project's VM the first touch of fresh memory is much of its cost.
//
// Both arrays come from calloc, so untouched pages stay unmapped zero pages.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <unordered_map>

namespace mawpf {

class LabelStore {
 public:
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  // Labels up to this far below a cell's first label fit its base. A
  // breadth-first search labels each cell's nearest state first, so it needs
  // little; a guided (A*) search may label a state first by a longer way and
  // lower it later.
  static constexpr int kDefaultSlack = 8;
  static constexpr int kGuidedSlack = 192;

  // `slots` labels in cells of `per_cell` slots (slots % per_cell == 0), all
  // unreached, with the default slack.
  void allocate(std::size_t slots, int per_cell);
  std::size_t size() const { return size_; }
  // For the cells not labelled yet (tests use 0: every lower relabel goes to the map).
  void set_slack(int slack) { slack_ = std::clamp(slack, 0, 253); }

  bool reached(std::size_t at) const { return offset_[at] != 0; }
  // The label at slot `at`, whose cell is `cell` (= at / per_cell).
  std::uint16_t get(std::size_t at, std::size_t cell) const {
    const std::uint8_t v = offset_[at];
    if (v == 0) return 0;
    if (v != kOverflow) return static_cast<std::uint16_t>(base_[cell] - 1 + v);
    return overflow_.find(at)->second;
  }
  std::uint16_t get(std::size_t at) const { return get(at, cell_of(at)); }
  void set(std::size_t at, std::uint16_t label) {
    if (offset_[at] == kOverflow) overflow_.erase(at);
    set_unreached(at, label);
  }
  // set() for a slot not reached yet (a breadth-first search labels each once).
  void set_unreached(std::size_t at, std::uint16_t label) {
    store(at, label - (base_of(cell_of(at), label) - 1), label);
  }
  // Sets the label when the slot is unreached or holds a larger one (a
  // guided search relaxing a predecessor); true when it did. Compares in
  // offsets, without rebuilding the old label.
  bool lower(std::size_t at, std::size_t cell, std::uint16_t label) {
    const int offset = label - (base_of(cell, label) - 1);
    const std::uint8_t old = offset_[at];
    if (old == kOverflow) {
      const auto it = overflow_.find(at);
      if (it->second <= label) return false;
      overflow_.erase(it);
    } else if (old != 0 && old <= offset) {
      return false;
    }
    store(at, offset, label);
    return true;
  }

  void clear();                       // every slot unreached
  void clear_cell(std::size_t cell);  // the slots of one cell unreached
  std::size_t bytes() const;
  std::size_t overflowed() const { return overflow_.size(); }

 private:
  static constexpr std::uint8_t kOverflow = 255;
  // The cell's base + 1, set from `label` when the cell has no label yet.
  std::uint16_t base_of(std::size_t cell, std::uint16_t label) {
    std::uint16_t& stored = base_[cell];
    if (stored == 0) stored = static_cast<std::uint16_t>(label > slack_ ? label - slack_ + 1 : 1);
    return stored;
  }
  void store(std::size_t at, int offset, std::uint16_t label) {
    if (offset >= 1 && offset < kOverflow) [[likely]] {
      offset_[at] = static_cast<std::uint8_t>(offset);
    } else {
      offset_[at] = kOverflow;
      overflow_[at] = label;
    }
  }
  std::size_t cell_of(std::size_t at) const { return shift_ >= 0 ? at >> shift_ : at / per_cell_; }

  template <class T>
  struct FreeDeleter {
    void operator()(T* p) const { std::free(p); }
  };
  std::unique_ptr<std::uint8_t[], FreeDeleter<std::uint8_t>> offset_;
  std::unique_ptr<std::uint16_t[], FreeDeleter<std::uint16_t>> base_;
  std::unordered_map<std::size_t, std::uint16_t> overflow_;
  std::size_t size_ = 0;
  std::size_t per_cell_ = 1;
  int shift_ = 0;  // log2(per_cell) when a power of two, else -1
  int slack_ = kDefaultSlack;
};

}  // namespace mawpf
