// An open-addressing hash map for the projection drivers' per-time-point
// tables: entries live in one dense vector in insertion order (so iteration
// is deterministic and cheap), the table holds their indices. clear() keeps
// the memory for the next time point unless it has become far too large.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "support/flat_set.hpp"

namespace pg::support {

// Empties a table of entries and slots for the next time point, keeping the
// memory unless it has become far too large for what it held.
template <class E>
void clear_table(std::vector<E>& entries, std::vector<uint32_t>& slots) {
  size_t n = entries.size();
  entries.clear();
  if (slots.size() > 1024 && n * 8 < slots.size()) {
    size_t cap = 16;
    while (cap < n * 2) cap *= 2;
    slots.assign(cap, 0);
    slots.shrink_to_fit();
    if (entries.capacity() > cap) entries.shrink_to_fit();
  } else {
    std::fill(slots.begin(), slots.end(), 0);
  }
}

template <class K, class V, class Hash, class Eq = std::equal_to<K>>
class FlatMap {
 public:
  using Entry = std::pair<K, V>;

  // (The slots are allocated by the first emplace: many maps stay empty,
  // such as the agenda's buckets of times not reached.)
  FlatMap() = default;

  // The entry for k, inserting (k, v) when absent; second: inserted.
  std::pair<Entry*, bool> emplace(const K& k, V v) {
    if (slots_.empty()) [[unlikely]] slots_.assign(8, 0);
    size_t h = Hash()(k);
    size_t mask = slots_.size() - 1;
    size_t i = support::fmix64(h) & mask;
    for (;; i = (i + 1) & mask) {
      uint32_t e = slots_[i];
      if (e == 0) break;
      if (Eq()(entries_[e - 1].first, k)) return {&entries_[e - 1], false};
    }
    entries_.emplace_back(k, std::move(v));
    slots_[i] = static_cast<uint32_t>(entries_.size());
    if (entries_.size() * 2 > slots_.size()) rehash(slots_.size() * 2);
    return {&entries_.back(), true};
  }

  Entry* find(const K& k) {
    if (slots_.empty()) return nullptr;
    size_t mask = slots_.size() - 1;
    for (size_t i = support::fmix64(Hash()(k)) & mask;; i = (i + 1) & mask) {
      uint32_t e = slots_[i];
      if (e == 0) return nullptr;
      if (Eq()(entries_[e - 1].first, k)) return &entries_[e - 1];
    }
  }

  void clear() { clear_table(entries_, slots_); }

  size_t size() const { return entries_.size(); }
  bool empty() const { return entries_.empty(); }
  Entry& at_index(size_t i) { return entries_[i]; }
  typename std::vector<Entry>::iterator begin() { return entries_.begin(); }
  typename std::vector<Entry>::iterator end() { return entries_.end(); }
  typename std::vector<Entry>::const_iterator begin() const { return entries_.begin(); }
  typename std::vector<Entry>::const_iterator end() const { return entries_.end(); }
  std::vector<Entry>& entries() { return entries_; }
  void swap(FlatMap& o) noexcept {
    entries_.swap(o.entries_);
    slots_.swap(o.slots_);
  }
  // Bytes held (for --stats estimates).
  size_t bytes() const { return entries_.capacity() * sizeof(Entry) + slots_.capacity() * sizeof(uint32_t); }

 private:
  void rehash(size_t cap) {
    slots_.assign(cap, 0);
    size_t mask = cap - 1;
    for (size_t e = 0; e < entries_.size(); ++e) {
      size_t i = support::fmix64(Hash()(entries_[e].first)) & mask;
      while (slots_[i]) i = (i + 1) & mask;
      slots_[i] = static_cast<uint32_t>(e + 1);
    }
  }

  std::vector<Entry> entries_;
  std::vector<uint32_t> slots_;
};

// The keys of a FlatMap<K, int> whose values would be the keys' insertion
// indices (a time point's configurations, numbered as they are found): the
// same table without the values. While there are fewer than 2^24 keys a
// slot also holds 8 more bits of its key's hash, so that a probe past other
// keys seldom loads them (a large time point's keys are not in the cache).
template <class K, class Hash, class Eq = std::equal_to<K>>
class FlatIndex {
 public:
  FlatIndex() : slots_(8, 0) {}

  // The index of k, inserting it when absent; second: inserted. (Inline:
  // out of line, the key goes through memory on the replay's hot path.)
  [[gnu::always_inline]] std::pair<int, bool> insert(const K& k) { return insert_hashed(k, hash_of(k)); }
  // The same with k's hash given (hash_of(k)): a time-point summary keeps
  // its nodes' hashes.
  [[gnu::always_inline]] std::pair<int, bool> insert_hashed(const K& k, uint64_t h) {
    const uint32_t tag = tag_of(h);
    size_t mask = slots_.size() - 1;
    size_t i = h & mask;
    for (;; i = (i + 1) & mask) {
      uint32_t e = slots_[i];
      if (e == 0) break;
      if ((e & ~idx_mask_) == tag && Eq()(keys_[(e & idx_mask_) - 1], k))
        return {static_cast<int>((e & idx_mask_) - 1), false};
    }
    keys_.push_back(k);
    slots_[i] = tag | static_cast<uint32_t>(keys_.size());
    if (keys_.size() * 2 > slots_.size() || keys_.size() == kTaggedMax) rehash(slots_.size() * 2);
    return {static_cast<int>(keys_.size() - 1), true};
  }
  static uint64_t hash_of(const K& k) { return support::fmix64(Hash()(k)); }
  // The index of k, or -1.
  int find(const K& k) const {
    const uint64_t h = support::fmix64(Hash()(k));
    const uint32_t tag = tag_of(h);
    size_t mask = slots_.size() - 1;
    for (size_t i = h & mask;; i = (i + 1) & mask) {
      uint32_t e = slots_[i];
      if (e == 0) return -1;
      if ((e & ~idx_mask_) == tag && Eq()(keys_[(e & idx_mask_) - 1], k)) return static_cast<int>((e & idx_mask_) - 1);
    }
  }
  const K& at(size_t i) const { return keys_[i]; }
  size_t size() const { return keys_.size(); }
  // Takes entry i out of the table: find() no longer answers it and an
  // insert of its key makes a new entry; at(i) and the others' numbers stay.
  void erase(size_t i) {
    const size_t mask = slots_.size() - 1;
    size_t hole = hash_of(keys_[i]) & mask;
    while ((slots_[hole] & idx_mask_) != i + 1) hole = (hole + 1) & mask;
    // Backward-shift deletion: an entry after the hole moves into it unless
    // its home slot lies after the hole (the probe sequences stay unbroken).
    for (size_t j = (hole + 1) & mask;; j = (j + 1) & mask) {
      const uint32_t e = slots_[j];
      if (e == 0) break;
      const size_t home = hash_of(keys_[(e & idx_mask_) - 1]) & mask;
      if (((j - home) & mask) >= ((j - hole) & mask)) {
        slots_[hole] = e;
        hole = j;
      }
    }
    slots_[hole] = 0;
    if (erased_.size() < keys_.size()) erased_.resize(keys_.size(), 0);
    erased_[i] = 1;
  }
  void clear() {
    erased_.clear();
    clear_table(keys_, slots_);
    if (idx_mask_ != kTaggedMask) {  // the slots were zeroed or reallocated: tags again
      idx_mask_ = kTaggedMask;
    }
  }
  // Bytes held (for --stats estimates).
  size_t bytes() const { return keys_.capacity() * sizeof(K) + slots_.capacity() * sizeof(uint32_t); }

 private:
  static constexpr uint32_t kTaggedMask = 0x00ffffffu;  // index bits while tagged
  static constexpr size_t kTaggedMax = kTaggedMask;     // keys at which the tags are dropped
  uint32_t tag_of(uint64_t h) const { return idx_mask_ == kTaggedMask ? static_cast<uint32_t>(h >> 56) << 24 : 0; }
  void rehash(size_t cap) {
    if (keys_.size() >= kTaggedMax) idx_mask_ = 0xffffffffu;
    slots_.assign(cap, 0);
    size_t mask = cap - 1;
    for (size_t e = 0; e < keys_.size(); ++e) {
      if (e < erased_.size() && erased_[e]) continue;
      const uint64_t h = support::fmix64(Hash()(keys_[e]));
      size_t i = h & mask;
      while (slots_[i]) i = (i + 1) & mask;
      slots_[i] = tag_of(h) | static_cast<uint32_t>(e + 1);
    }
  }
  std::vector<K> keys_;
  std::vector<uint32_t> slots_;
  std::vector<uint8_t> erased_;  // (only after an erase)
  uint32_t idx_mask_ = kTaggedMask;
};

}  // namespace pg::support
