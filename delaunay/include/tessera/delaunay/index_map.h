// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// detail::IndexMap: a flat open-addressing map Index -> Index, for Triangulation3's hidden
/// points (cell -> first hidden vertex). A lookup is one multiplicative hash and, at load <= 1/2,
/// about one cache line; std::unordered_map's was a division by a prime bucket count, a bucket
/// load and a node load, and a node allocation per insertion.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "tessera/kernel/point.h"

namespace tessera::delaunay::detail {

/// Map Index -> Index with linear probing and backward-shift deletion (no tombstones). The key
/// NONE is reserved. Pointers returned by find() and try_emplace() stay valid until the next
/// insertion or erasure.
class IndexMap {
 public:
  /// The value of `key`, or nullptr.
  Index* find(Index key) { return const_cast<Index*>(std::as_const(*this).find(key)); }
  /// The value of `key`, or nullptr.
  const Index* find(Index key) const {
    if (size_ == 0) return nullptr;
    for (std::size_t h = home(key);; h = (h + 1) & mask_) {
      if (slots_[h].key == key) return &slots_[h].value;
      if (slots_[h].key == NONE) return nullptr;
    }
  }
  /// 1 if `key` is present, else 0.
  std::size_t count(Index key) const { return find(key) != nullptr ? 1 : 0; }
  /// Inserts key -> value unless key is present; returns its value and whether it was inserted.
  std::pair<Index*, bool> try_emplace(Index key, Index value) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    std::size_t h = home(key);
    for (; slots_[h].key != NONE; h = (h + 1) & mask_)
      if (slots_[h].key == key) return {&slots_[h].value, false};
    slots_[h] = {key, value};
    ++size_;
    return {&slots_[h].value, true};
  }
  /// Removes `key` if present.
  void erase(Index key) {
    if (size_ == 0) return;
    std::size_t i = home(key);
    while (slots_[i].key != key) {
      if (slots_[i].key == NONE) return;
      i = (i + 1) & mask_;
    }
    // Backward shift: move each later entry of the run whose home is not in (i, j] into the gap.
    for (std::size_t j = (i + 1) & mask_; slots_[j].key != NONE; j = (j + 1) & mask_) {
      const std::size_t k = home(slots_[j].key);
      if (((j - k) & mask_) >= ((j - i) & mask_)) {
        slots_[i] = slots_[j];
        i = j;
      }
    }
    slots_[i].key = NONE;
    --size_;
  }
  /// Number of entries.
  std::size_t size() const { return size_; }
  /// Bytes of the slot array.
  std::size_t memory_bytes() const { return slots_.capacity() * sizeof(Slot); }
  /// Removes every entry (keeps the slot array).
  void clear() {
    if (size_ == 0) return;
    for (Slot& s : slots_) s.key = NONE;
    size_ = 0;
  }

 private:
  struct Slot {
    Index key;
    Index value;
  };
  std::size_t home(Index key) const {
    return std::size_t((std::uint64_t(key) * 0x9E3779B97F4A7C15ull) >> 32) & mask_;
  }
  void grow() {
    std::vector<Slot> old(std::max<std::size_t>(64, 2 * slots_.size()), Slot{NONE, NONE});
    old.swap(slots_);
    mask_ = slots_.size() - 1;
    size_ = 0;
    for (const Slot& s : old)
      if (s.key != NONE) try_emplace(s.key, s.value);
  }
  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

}  // namespace tessera::delaunay::detail
