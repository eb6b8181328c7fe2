// An open-addressing hash set of pointers for the intern tables: one probe
// sequence in a flat array, no allocation per element. Elements are never
// removed. `Hash` gives an element's (cached) hash; `Match(elem, key)` says
// whether an element is the one looked for. The collector's sweep removes
// elements one by one (erase) or in bulk (erase_if, which rebuilds the table).
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pg::support {

// A strong 64-bit finaliser (murmur3) so that linear probing sees well
// spread hashes even when the inputs are pointers or small integers.
inline uint64_t fmix64(uint64_t k) {
  k ^= k >> 33;
  k *= 0xff51afd7ed558ccdull;
  k ^= k >> 33;
  k *= 0xc4ceb9fe1a85ec53ull;
  k ^= k >> 33;
  return k;
}

template <class P>
class FlatSet {
 public:
  // 8 slots to begin with (the intern tables have dozens of shards, most of
  // them nearly empty in a short run); clear() and erase_if keep 64.
  FlatSet() : slots_(8, nullptr), hashes_(8, 0) {}

  // Finds the element matching `match` with hash h, or nullptr.
  template <class Match>
  P find(uint64_t h, Match&& match) const {
    size_t mask = slots_.size() - 1;
    for (size_t i = h & mask;; i = (i + 1) & mask) {
      P e = slots_[i];
      if (!e) return nullptr;
      if (hashes_[i] == h && match(e)) return e;
    }
  }

  // Inserts an element known to be absent.
  void insert(uint64_t h, P e) {
    if ((size_ + 1) * 2 > slots_.size()) grow();
    place(h, e);
    ++size_;
  }

  size_t size() const { return size_; }

  // Removes element e with hash h, which must be in the set (backward-shift
  // deletion: the elements after it in its probe run move up, so that no
  // tombstone is left and find stays correct).
  void erase(uint64_t h, P e) {
    const size_t mask = slots_.size() - 1;
    size_t i = h & mask;
    while (slots_[i] != e) i = (i + 1) & mask;
    for (size_t j = i;;) {
      j = (j + 1) & mask;
      if (!slots_[j]) break;
      const size_t home = hashes_[j] & mask;
      // The element at j may fill the hole at i unless its home lies
      // cyclically in (i, j].
      const bool stays = i <= j ? (i < home && home <= j) : (i < home || home <= j);
      if (stays) continue;
      slots_[i] = slots_[j];
      hashes_[i] = hashes_[j];
      i = j;
    }
    slots_[i] = nullptr;
    hashes_[i] = 0;
    --size_;
  }

  // Removes every element for which dead(e) holds and rebuilds the table
  // at a size fitting the survivors (a quarter full, at least 64 slots).
  // The arrays are reused where their size stays within four times the
  // fitting one (a sweep after every few thousand new elements would
  // otherwise reallocate, and the kernel clear, the same memory each time).
  template <class Dead>
  size_t erase_if(Dead&& dead) {
    keep_.clear();
    keeph_.clear();
    for (size_t i = 0; i < slots_.size(); ++i)
      if (slots_[i] && !dead(slots_[i])) keep_.push_back(slots_[i]), keeph_.push_back(hashes_[i]);
    const size_t keep = keep_.size();
    size_t removed = size_ - keep;
    size_t cap = 64;
    while (cap < keep * 4) cap *= 2;
    if (slots_.size() >= cap && slots_.size() <= 4 * cap) {
      std::fill(slots_.begin(), slots_.end(), nullptr);
      std::fill(hashes_.begin(), hashes_.end(), 0);
    } else {
      slots_.assign(cap, nullptr);
      hashes_.assign(cap, 0);
    }
    for (size_t i = 0; i < keep; ++i) place(keeph_[i], keep_[i]);
    size_ = keep;
    if (keep_.capacity() > 4 * keep + 1024) {
      keep_.shrink_to_fit();
      keeph_.shrink_to_fit();
    }
    return removed;
  }

  void clear() {
    slots_.assign(64, nullptr);
    hashes_.assign(64, 0);
    size_ = 0;
  }

 private:
  void place(uint64_t h, P e) {
    size_t mask = slots_.size() - 1;
    size_t i = h & mask;
    while (slots_[i]) i = (i + 1) & mask;
    slots_[i] = e;
    hashes_[i] = h;
  }
  void grow() {
    std::vector<P> old = std::move(slots_);
    std::vector<uint64_t> oldh = std::move(hashes_);
    slots_.assign(old.size() * 2, nullptr);
    hashes_.assign(old.size() * 2, 0);
    for (size_t i = 0; i < old.size(); ++i)
      if (old[i]) place(oldh[i], old[i]);
  }
  std::vector<P> slots_;
  std::vector<uint64_t> hashes_;
  std::vector<P> keep_;  // erase_if's survivors (kept for reuse)
  std::vector<uint64_t> keeph_;
  size_t size_ = 0;
};

}  // namespace pg::support
