// How the exact driver (exact_driver.hpp) keys a configuration: compact keys (the
// program and the fluent part, relative to a structure's time) with a side
// table for the others (Wides), or whole configurations (NoWides); and a
// time point's bucket of merged configurations in the agenda (CBucket).
#pragma once
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "projection/collection.hpp"
#include "projection/stepper.hpp"
#include "support/flat_map.hpp"

namespace pg::projection::detail {

// A configuration as the exact driver keeps it (in the agenda's buckets, the
// index and the ends): 16 bytes, the program and the fluent part, when there
// is no aux component, no step count and the state's time is the time of the
// structure that holds it (a bucket's time point, the index's now, an end's
// time), so that a jump or a replayed step interns no state (the state is
// made only when a configuration is resolved or ends); otherwise the state
// and, tagged by the low bit (programs are aligned), the configuration's
// number in a side table of whole configurations (Wides) that the structure
// keeps beside it.
struct CKey {
  uintptr_t a;    // the program, or (number in the Wides << 1) | 1
  const void* b;  // compact: the fluent part (Fluents); wide: the state
  bool operator==(const CKey& o) const { return a == o.a && b == o.b; }
  bool wide() const { return a & 1; }
};
struct CKeyHash {
  size_t operator()(const CKey& k) const {
    size_t h = k.a * 0x9e3779b97f4a7c15ull;
    h ^= reinterpret_cast<size_t>(k.b) + 0x7f4a7c15 + (h << 6) + (h >> 2);
    h ^= 0x1234567 + (h << 6) + (h >> 2);
    h ^= (h << 6) + (h >> 2);
    return h;
  }
};
// The whole configurations behind a structure's wide keys, each once (so
// that equal configurations have equal keys). Made on the first one.
// Every key is relative to a time `t` (the structure's): a compact key's
// configuration has the state of its fluent part at t.
class Wides {
 public:
  using Key = CKey;
  using Hash = CKeyHash;
  static CKey make(T prog, semantics::Fluents f, const Num&) { return CKey{reinterpret_cast<uintptr_t>(prog), f}; }
  static bool is_wide(const CKey& k) { return k.wide(); }
  static T compact_prog(const CKey& k) { return reinterpret_cast<T>(k.a); }
  static semantics::Fluents compact_fl(const CKey& k) { return static_cast<semantics::Fluents>(k.b); }
  [[gnu::always_inline]] CKey key(const Config& c, const Num& t) {
    if (!c.aux && c.steps == 0 && c.s->start.identical(t)) return CKey{reinterpret_cast<uintptr_t>(c.prog), c.s->fl};
    return wide_key(c);
  }
  [[gnu::always_inline]] Config config(const CKey& k, const Num& t) const {
    if (!k.wide()) return Config{compact_prog(k), semantics::state_at(compact_fl(k), t), nullptr, 0};
    return t_->at(k.a >> 1);
  }
  T prog(const CKey& k) const { return k.wide() ? t_->at(k.a >> 1).prog : compact_prog(k); }
  // The deterministic order of a time point's roots: by the ids of the
  // fluent part (compact) or of the state (wide), the two kept apart.
  static uint64_t order_id(const CKey& k) {
    return k.wide() ? static_cast<State>(k.b)->id * 2 + 1 : compact_fl(k)->id * 2;
  }
  void mark(Collection& gc, const CKey& k) const {
    if (k.wide()) gc.mark(t_->at(k.a >> 1));
    else gc.mark(compact_prog(k), compact_fl(k));
  }
  void clear() {
    if (t_) t_->clear();
  }
  bool empty() const { return !t_ || t_->size() == 0; }
  size_t bytes() const { return t_ ? sizeof(*t_) + t_->bytes() : 0; }
  void swap(Wides& o) noexcept { t_.swap(o.t_); }

 private:
  [[gnu::noinline]] CKey wide_key(const Config& c) {
    if (!t_) t_ = std::make_unique<support::FlatIndex<Config, ConfigHash>>();
    return CKey{(static_cast<uintptr_t>(t_->insert(c).first) << 1) | 1, c.s};
  }
  std::unique_ptr<support::FlatIndex<Config, ConfigHash>> t_;
};

// The same interface for whole configurations as keys (where the first
// configurations are wide already: closed loop, --max-steps).
class NoWides {
 public:
  using Key = Config;
  using Hash = ConfigHash;
  static Config make(T prog, semantics::Fluents f, const Num& t) {
    return Config{prog, semantics::state_at(f, t), nullptr, 0};
  }
  static bool is_wide(const Config& k) { return k.aux || k.steps; }
  static T compact_prog(const Config& k) { return k.prog; }
  static semantics::Fluents compact_fl(const Config& k) { return k.s->fl; }
  const Config& key(const Config& c, const Num&) const { return c; }
  const Config& config(const Config& k, const Num&) const { return k; }
  T prog(const Config& k) const { return k.prog; }
  static uint64_t order_id(const Config& k) { return k.s->id; }
  void mark(Collection& gc, const Config& k) const { gc.mark(k); }
  void clear() {}
  bool empty() const { return true; }
  size_t bytes() const { return 0; }
  void swap(NoWides&) noexcept {}
};

// A time point's configurations in the agenda, merged, with their weights.
template <class W, class Wd>
class CBucket {
 public:
  using Key = typename Wd::Key;
  using Entry = std::pair<Key, W>;
  // A configuration (whose state is at time t) or a key relative to t
  // (kept in `src`, another structure's Wides). A bucket's keys are
  // relative to the time of its first one (later ones compare equal to it,
  // and are wide where they are not identical).
  std::pair<Entry*, bool> emplace(const Config& c, const Num& t, W w) {
    at(t);
    return map_.emplace(wides_.key(c, time_), std::move(w));
  }
  std::pair<Entry*, bool> emplace(const Wd& src, const Key& k, const Num& t, W w) {
    if (at(t) && !Wd::is_wide(k)) return map_.emplace(k, std::move(w));
    return map_.emplace(wides_.key(src.config(k, t), time_), std::move(w));
  }
  Config config(const Key& k) const { return wides_.config(k, time_); }
  // Whether t is the bucket's time (its keys are relative to that).
  bool at_time(const Num& t) const { return t.identical(time_); }
  void mark(Collection& gc) {
    for (auto& [k, w] : map_) wides_.mark(gc, k);
  }
  T prog(const Key& k) const { return wides_.prog(k); }
  size_t size() const { return map_.size(); }
  std::vector<Entry>& entries() { return map_.entries(); }
  auto begin() { return map_.begin(); }
  auto end() { return map_.end(); }
  void clear() {
    map_.clear();
    wides_.clear();
  }
  void swap(CBucket& o) noexcept {
    map_.swap(o.map_);
    wides_.swap(o.wides_);
    std::swap(time_, o.time_);
  }
  size_t bytes() const { return map_.bytes() + wides_.bytes(); }

 private:
  // Whether t is the bucket's time (it is when the bucket is empty).
  [[gnu::always_inline]] bool at(const Num& t) {
    if (map_.size() == 0) {
      time_ = t;
      return true;
    }
    return t.identical(time_);
  }
  support::FlatMap<Key, W, typename Wd::Hash> map_;
  Wd wides_;
  Num time_;
};

}  // namespace pg::projection::detail
