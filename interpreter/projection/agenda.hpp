// The agenda of exact projection (exact_driver.hpp): the time points still to be
// expanded, each a bucket of merged configurations.
#pragma once
#include <cstdint>
#include <map>
#include <vector>

#include "projection/stepper.hpp"

namespace pg::projection::detail {

struct NumLess {
  bool operator()(const Num& a, const Num& b) const { return a < b; }
};

// The agenda of exact projection: the configurations of each later time
// point, merged, taken earliest first. Most programs' times are small exact
// integers: while every pending time is one, within a window of kMaxRing
// seconds of the earliest, the buckets sit in a ring indexed by the time
// (no node allocation, no comparison of numbers). Any other time moves the
// pending buckets into an ordered map, which takes every time until it is
// empty again; the two never hold buckets at once, so the order of time
// points (and which configurations meet in one bucket: times that compare
// equal) is the map's, as before the ring.
template <class Bucket>
class Agenda {
 public:
  Agenda() : ring_(kMinRing), occ_(kMinRing / 64, 0) {}
  bool empty() const { return live_ == 0 && map_.empty(); }
  // The bucket of time t (created empty).
  Bucket& at(const Num& t) {
    int64_t v;
    if (map_.empty() && t.small_integer(v) && v > -kLimit && v < kLimit) {
      if (live_ == 0) {
        base_ = v;
        head_ = 0;
      }
      if (v >= base_) {
        const uint64_t off = static_cast<uint64_t>(v - base_);
        if (off >= ring_.size() && off < kMaxRing) grow(off + 1);
        if (off < ring_.size()) {
          const size_t i = (head_ + off) & (ring_.size() - 1);
          if (!(occ_[i >> 6] >> (i & 63) & 1)) {
            occ_[i >> 6] |= uint64_t{1} << (i & 63);
            ++live_;
          }
          return ring_[i];
        }
      }
    }
    to_map();
    auto it = map_.find(t);
    if (it != map_.end()) return it->second;
    if (spare_.empty()) return map_.emplace(t, Bucket{}).first->second;
    Bucket& b = map_.emplace(t, std::move(spare_.back())).first->second;
    spare_.pop_back();
    return b;
  }
  // The earliest time point's time; its bucket is swapped with `out` (an
  // empty one, which takes its place for reuse).
  Num pop(Bucket& out) {
    if (live_ == 0) {
      auto first = map_.begin();
      Num t = first->first;
      out.swap(first->second);
      spare_.push_back(std::move(first->second));
      map_.erase(first);
      return t;
    }
    const size_t i = first_slot();
    base_ += static_cast<int64_t>((i - head_) & (ring_.size() - 1));
    head_ = i;
    occ_[i >> 6] &= ~(uint64_t{1} << (i & 63));
    --live_;
    out.swap(ring_[i]);
    return Num(base_);
  }
  // The earliest pending time (not empty).
  Num front() const {
    if (live_ == 0) return map_.begin()->first;
    return Num(base_ + static_cast<int64_t>((first_slot() - head_) & (ring_.size() - 1)));
  }
  // f(bucket) for each pending time point, earliest first.
  template <class F>
  void for_each(F&& f) {
    if (live_ == 0) {
      for (auto& [t, b] : map_) f(b);
      return;
    }
    const size_t mask = ring_.size() - 1;
    for (size_t k = 0, seen = 0; seen < live_; ++k) {
      const size_t i = (head_ + k) & mask;
      if (occ_[i >> 6] >> (i & 63) & 1) {
        f(ring_[i]);
        ++seen;
      }
    }
  }
  size_t count() const { return live_ + map_.size(); }

 private:
  static constexpr size_t kMinRing = 64, kMaxRing = size_t{1} << 12;
  static constexpr int64_t kLimit = int64_t{1} << 62;
  size_t first_slot() const {
    // The first occupied slot from head_ on (live_ > 0).
    const size_t n = ring_.size(), words = n / 64;
    size_t w = head_ >> 6;
    uint64_t bits = occ_[w] & (~uint64_t{0} << (head_ & 63));
    for (size_t k = 0; k <= words; ++k) {
      if (bits) return (w << 6) + static_cast<size_t>(__builtin_ctzll(bits));
      w = (w + 1) & (words - 1);
      bits = occ_[w];
    }
    return head_;  // not reached
  }
  void grow(uint64_t need) {
    size_t n = ring_.size();
    while (n < need) n *= 2;
    std::vector<Bucket> ring(n);
    std::vector<uint64_t> occ(n / 64, 0);
    const size_t mask = ring_.size() - 1;
    for (size_t k = 0; k < ring_.size(); ++k) {
      const size_t i = (head_ + k) & mask;
      ring[k].swap(ring_[i]);
      if (occ_[i >> 6] >> (i & 63) & 1) occ[k >> 6] |= uint64_t{1} << (k & 63);
    }
    ring_ = std::move(ring);
    occ_ = std::move(occ);
    head_ = 0;
  }
  // Moves the ring's buckets into the map.
  void to_map() {
    if (live_ == 0) return;
    const size_t mask = ring_.size() - 1;
    for (size_t k = 0; live_ > 0; ++k) {
      const size_t i = (head_ + k) & mask;
      if (!(occ_[i >> 6] >> (i & 63) & 1)) continue;
      occ_[i >> 6] &= ~(uint64_t{1} << (i & 63));
      --live_;
      Bucket b;
      if (!spare_.empty()) {
        b = std::move(spare_.back());
        spare_.pop_back();
      }
      b.swap(ring_[i]);
      map_.emplace(Num(base_ + static_cast<int64_t>(k)), std::move(b));
    }
  }
  std::vector<Bucket> ring_;
  std::vector<uint64_t> occ_;  // occupied slots of ring_
  int64_t base_ = 0;           // the time of slot head_ (ring times are in [base_, base_ + size))
  size_t head_ = 0;
  size_t live_ = 0;            // occupied slots
  std::map<Num, Bucket, NumLess> map_;
  std::vector<Bucket> spare_;  // buckets of finished time points, for reuse
};

}  // namespace pg::projection::detail
