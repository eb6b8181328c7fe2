// Whole-time-point summaries for exact projection (docs/architecture.md,
// "Time-point summaries"): what one root configuration does within its time
// point, kept across time points for the times at which it is the same.
//
// A summary is the root's sub-graph at its time point, as the depth-first
// expansion found it (each configuration a program and the fluents at that
// time, in a topological order, the root first), with every end of it
// (final, blocked, or a jump to a later time). When the root comes back at a
// later time point inside the summary's interval of validity, the driver
// replays the
// sub-graph through the time point's index instead of resolving it node by
// node: the same configurations, transitions and merges as the expansion,
// each node complete (kind, children, probabilities, end), so that weights
// propagate through replayed nodes as through expanded ones. Only relative
// steppers (PlainStepper in merged exact projection) can say for which
// times a resolution stays the same.
#pragma once
#include <cstdint>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "projection/stepper.hpp"
#include "support/flat_map.hpp"

namespace pg::projection {

template <class W>
struct Summary {
  // 64 bytes in double mode: a time point reads every root's summary, and
  // the summaries of a large time point do not all stay in the cache.
  struct Local {
    T prog = nullptr;
    semantics::Fluents fl = nullptr;
    uint64_t h = 0;       // the hash of (prog, fl) in the driver's index (compact keys), made once at the store
    T at_prog = nullptr;  // Final/Blocked/Jump: the program at the end (Jump: after it, already shifted)
    std::conditional_t<std::is_same_v<W, double>, double, Num> p[2]{};  // Step: as the driver's nodes hold them
    int child[2] = {-1, -1};  // Step: the children; Jump: child[0] indexes wakes
    uint8_t kind = 0;  // Resolution::Kind
    uint8_t n = 0;     // Step: children
  };
  struct Wake {
    Num time_c, time_k;  // the wake time is time_c * now + time_k
  };
  semantics::Validity valid;
  std::vector<Local> nodes;  // topological order; nodes[0] is the root
  std::vector<Wake> wakes;   // the jumps' wake times
};

// The summaries of one projection, keyed by the root's program and fluents.
// Given up when they do not pay (configurations that never come back).
template <class W>
class SummaryCache {
 public:
  using Key = ProgFluents;

  // `tally` counts across the projections a stepper makes (exact
  // projection by class): summaries given up in one stay off in the next.
  SummaryCache(bool on, SummaryTally& tally) : on_(on && !tally.given_up()), t_(tally) {}
  bool on() const { return on_; }

  // The summary of (prog, fl) valid at `now`, or nullptr (valid until the
  // next store).
  const Summary<W>* find(T prog, semantics::Fluents fl, const Num& now) {
    // The last key found answers again without a probe (the coin loop's one
    // root is the same configuration every second).
    auto* e = last_ && last_->first == Key{prog, fl} ? last_ : map_.find(Key{prog, fl});
    if (!e || !e->second.valid.contains(now)) return nullptr;
    last_ = e;
    ++t_.hits;
    return &e->second;
  }
  void store(T prog, semantics::Fluents fl, Summary<W>&& s) {
    ++t_.builds;
    last_ = nullptr;  // (the entries may move)
    // A cache that does not pay is given up; a full one starts again.
    if (t_.given_up()) {
      on_ = false;
      map_.clear();
      ++epoch_;
      return;
    }
    if (map_.size() >= kMaxEntries) map_.clear(), ++epoch_;
    auto [e, fresh] = map_.emplace(Key{prog, fl}, Summary<W>{});
    e->second = std::move(s);
    (void)fresh;
  }
  // The summaries' terms and fluents are roots of a collection.
  void mark() const {
    for (auto& [k, s] : map_) {
      for (auto& l : s.nodes) {
        ast::gc::mark(l.prog);
        semantics::state_gc::mark(l.fl);
        if (l.at_prog) ast::gc::mark(l.at_prog);
      }
    }
  }
  // What find would answer, without counting it.
  const Summary<W>* peek(T prog, semantics::Fluents fl, const Num& now) {
    auto* e = map_.find(Key{prog, fl});
    return e && e->second.valid.contains(now) ? &e->second : nullptr;
  }
  // Counts n finds that answered without making them (the exact driver's
  // carried graph: its roots' summaries are known to hold).
  void count_hits(uint64_t n) { t_.hits += n; }
  // Changes whenever summaries are dropped (the cache emptied or given up):
  // a summary found before is then not found again.
  uint64_t epoch() const { return epoch_; }
  uint64_t hits() const { return t_.hits; }
  uint64_t builds() const { return t_.builds; }

 private:
  static constexpr size_t kMaxEntries = size_t{1} << 16;
  bool on_;
  SummaryTally& t_;
  // Open addressing over the summaries in insertion order (a lookup per
  // root of every time point).
  support::FlatMap<Key, Summary<W>, ProgFluentsHash> map_;
  std::pair<Key, Summary<W>>* last_ = nullptr;  // the entry of the last find that answered
  uint64_t epoch_ = 0;
};

}  // namespace pg::projection
