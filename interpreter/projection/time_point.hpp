// The graph of the time point the exact driver (exact_driver.hpp) expands:
// its nodes, the ends they lead to, and the Step probabilities they share.
#pragma once
#include <bit>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "projection/stepper.hpp"

namespace pg::projection::detail {

// A configuration of the time point being expanded: what propagation needs
// of its resolution, and nothing else (the end configuration and wake time
// of a final, blocked or jumping node are kept aside in `ends`, a Step's
// probabilities in the time point's table of them, Probs).
// Node i's configuration is entry i of the time point's index (entries are
// kept in insertion order).
template <class W>
struct Node {
  W w{};
  int child_idx[2] = {-1, -1};  // Step: the children; otherwise child_idx[0] is end()
  // Until the node is expanded: its depth, the STEPs from a root of the time
  // point (no progress past kMaxInstantSteps); then, for a Step, the number
  // of its children's probabilities in Probs.
  uint32_t depth_or_p = 0;
  uint8_t kind = 0;          // Resolution::Kind
  uint8_t n = 0;             // Step: children
  uint8_t colour = 0;        // 0 new, 1 on stack, 2 done
  bool cut = false;          // --max-steps reached before a step
  // Final/Blocked/Jump, and a Step cut under --explain: index into ends.
  int& end() { return child_idx[0]; }
  int end() const { return child_idx[0]; }
};
template <class K>
struct End {
  K at;   // (in the index's Wides, relative to t)
  Num t;  // the end's time: now, or a Jump's wake time
};

// The Step probabilities of a time point's nodes, as the weight type where
// that is exact (double mode: a Num probability becomes a double anyway when
// it is multiplied in). Few programs have many different ones: a pair equal
// (bit for bit) to one of the last two kept is not kept again.
template <class W>
class Probs {
 public:
  using P = std::conditional_t<std::is_same_v<W, double>, double, Num>;
  struct Pair {
    P p[2]{};
  };
  [[gnu::always_inline]] uint32_t add(const P& p0, const P& p1) {
    for (uint32_t r : recent_)
      if (r < v_.size() && same(v_[r].p[0], p0) && same(v_[r].p[1], p1)) return r;
    return push(p0, p1);
  }
  const Pair& operator[](uint32_t i) const { return v_[i]; }
  void clear() {
    v_.clear();
    recent_[0] = recent_[1] = ~uint32_t{0};
  }
  size_t bytes() const { return v_.capacity() * sizeof(Pair); }

 private:
  [[gnu::noinline]] uint32_t push(const P& p0, const P& p1) {
    const uint32_t id = static_cast<uint32_t>(v_.size());
    v_.push_back(Pair{{p0, p1}});
    recent_[1] = recent_[0];
    recent_[0] = id;
    return id;
  }
  static bool same(double a, double b) { return std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b); }
  static bool same(const Num& a, const Num& b) { return a.identical(b); }
  std::vector<Pair> v_;
  uint32_t recent_[2] = {~uint32_t{0}, ~uint32_t{0}};
};

}  // namespace pg::projection::detail
