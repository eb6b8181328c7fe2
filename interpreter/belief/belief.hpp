// The belief state of LANGUAGE.md section 6 (the paper's p and ll): a
// weighted set of (possible world state, low-level process model)
// configurations, normalised and interned so equal beliefs are one pointer.
#pragma once
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "semantics/engine.hpp"
#include "semantics/walk.hpp"
#include "support/weight.hpp"

namespace pg::belief {

using ast::T;
using semantics::State;
using support::Num;

template <class W>
struct Entry {
  State s;
  T ll;
  W w;
};

template <class W>
struct BeliefNode {
  std::vector<Entry<W>> entries;  // sorted by (state id, ll id); weights sum to 1
  size_t hash = 0;
  uint64_t id = 0;  // creation order (64 bits: never wraps however long a run collects)
  mutable bool marked = false;  // kept, during a collection (gc_mark)
};

template <class W>
using Belief = const BeliefNode<W>*;

struct PairHash {
  size_t operator()(const std::pair<const void*, T>& k) const {
    return std::hash<const void*>()(k.first) * 31 + std::hash<const void*>()(k.second);
  }
};

// Belief update over one Engine (not thread-safe; one per thread).
template <class W>
class Updater {
 public:
  explicit Updater(semantics::Engine& e) : e_(e) {}

  // One configuration per initial situation, each with kernelProc.
  Belief<W> initial(const std::vector<std::pair<Num, State>>& init);
  // Every configuration advanced to time t (LANGUAGE.md §6 "Advance to time T").
  Belief<W> advance(Belief<W> b, const Num& t);
  // An ordinary action (controller action or tUpdate) at time t: advance, then apply.
  Belief<W> act(Belief<W> b, T ground, const Num& t);
  // An observed reply at time t: advance, keep the configurations about to
  // execute exactly it, execute it. nullopt when no configuration predicted it.
  std::optional<Belief<W>> observe(Belief<W> b, T reply, const Num& t);
  // The normalised weight of the configurations where f holds.
  W bel(Belief<W> b, T f);
  Num bel_num(Belief<W> b, T f) { return support::num_of_weight(bel(b, f)); }

  // Builds an interned belief from raw (unnormalised, unmerged) entries; nullptr if empty.
  Belief<W> make(std::vector<Entry<W>> entries);

  // Collection of the beliefs no longer used, alongside ast::gc and
  // semantics::state_gc (a run's, online/run_collection.hpp): beliefs made
  // while the scope is open are young; gc_mark keeps one (and marks its
  // entries' states and programs); gc_sweep, after all marking and before
  // the terms and states are swept, frees the young beliefs not marked,
  // empties the act/observe memos and drops bel's answers about a freed
  // belief or a formula about to be freed. Not in particle mode (the
  // memos there are not caches: a resampling draws random numbers).
  void gc_open();
  void gc_close();
  void gc_mark(Belief<W> b);
  // gc_mark of every young belief with an entry at time t or later.
  void gc_mark_from(const Num& t);
  size_t gc_sweep();

  // Particle mode (run --particles N): whenever a belief has more than N
  // configurations it is resampled (systematic resampling) to at most N
  // particles, weights count/N. Observations that keep few particles are
  // reported in take_warnings().
  void set_particles(size_t n, uint64_t seed) {
    particles_ = n;
    rng_state_ = seed * 0x9e3779b97f4a7c15ull + 1;
  }
  std::vector<std::string> take_warnings() { return std::move(warnings_); }

 private:
  void advance_entry(const Entry<W>& en, const Num& t, std::vector<Entry<W>>& out);
  // make()'s entries of es (sorted, merged, normalised; resampled with
  // particles) into `entries`; false when none has a weight.
  bool normalise(std::vector<Entry<W>>& es, std::vector<Entry<W>>& entries);
  // The entries of b advanced to t, for act and observe: advance(b, t)'s
  // (set into a) with particles, else the same entries not interned (a =
  // nullptr; valid until the next call).
  const std::vector<Entry<W>>* advanced(Belief<W> b, const Num& t, Belief<W>& a);
  // make() of es (which it reorders): normalised into probe_, copied into a
  // node of its own only when no equal belief exists.
  Belief<W> intern(std::vector<Entry<W>>& es);
  struct AdvanceItem {
    T p;
    State s;
    W w;
    semantics::InstantGuard guard;  // the run's configurations at its time point
    int32_t path;  // its last branch in path_ (-1: none yet)
  };
  // advance_entry's results memoised by (state, process model, time): the
  // entries of the beliefs at one time point share their configurations
  // (tiger: 46% of the advances). A result keeps the factors its weight was
  // multiplied by, in order, so that a hit computes the same weight as the
  // walk, bit for bit. Direct-mapped, as the act/observe memo, and used
  // from the kAdvanceFrom-th advance on: a short projection (savePaint: 108
  // advances, 8 repeated) would pay for the table and its vectors without
  // being repaid.
  struct AdvancedTo {
    State s;
    T p;
    uint32_t first, n;  // its factors in the slot's factors
  };
  struct AdvanceSlot {
    State s = nullptr;
    T ll = nullptr;
    Num t;
    std::vector<AdvancedTo> results;
    std::vector<W> factors;
  };
  static constexpr unsigned kAdvanceBits = 6;
  static constexpr uint64_t kAdvanceFrom = 256;
  uint64_t advances_ = 0;
  std::vector<AdvanceSlot> advance_memo_;
  // The branches taken during one advance_entry: (factor, previous branch).
  std::vector<std::pair<W, int32_t>> path_;
  // Scratch space reused by every update (none of them is re-entered: the
  // process models run without a belief): advance's entries and normalised
  // ones, act's and observe's results, advance_entry's stack, make()'s probe.
  std::vector<Entry<W>> raw_, adv_, out_;
  std::vector<AdvanceItem> stack_;
  BeliefNode<W> probe_;
  semantics::Engine& e_;
  size_t particles_ = 0;
  uint64_t rng_state_ = 1;
  bool resampled_last_ = false;                 // the last make() resampled
  std::unordered_set<const void*> approx_;      // beliefs that descend from a resampling
  Belief<W> mark(Belief<W> r, Belief<W> from) {
    if (r && (resampled_last_ || (from && approx_.count(from)))) approx_.insert(r);
    return r;
  }
  std::vector<std::string> warnings_;
  double next_uniform();
  std::vector<Entry<W>> resample(std::vector<Entry<W>> es);
  struct Hash {
    size_t operator()(const BeliefNode<W>* b) const { return b->hash; }
  };
  struct Eq {
    bool operator()(const BeliefNode<W>* a, const BeliefNode<W>* b) const;
  };
  std::unordered_set<const BeliefNode<W>*, Hash, Eq> table_;
  std::deque<BeliefNode<W>> nodes_;
  std::vector<BeliefNode<W>*> free_;   // freed nodes, reused (with their entries' capacity)
  std::vector<BeliefNode<W>*> young_;  // made while a collection scope is open
  static constexpr uint64_t kClosed = UINT64_MAX;
  uint64_t next_id_ = 0, young_from_ = kClosed;  // the first young id (kClosed: no scope)
  struct KeyHash {
    size_t operator()(const std::tuple<const void*, T, Num>& k) const {
      return std::hash<const void*>()(std::get<0>(k)) * 31 + std::hash<const void*>()(std::get<1>(k)) * 7 +
             std::get<2>(k).hash();
    }
  };
  struct KeyEq {
    bool operator()(const std::tuple<const void*, T, Num>& a, const std::tuple<const void*, T, Num>& b) const {
      return std::get<0>(a) == std::get<0>(b) && std::get<1>(a) == std::get<1>(b) && std::get<2>(a).identical(std::get<2>(b));
    }
  };
  // act and observe are memoised on (belief, action, time). With particles
  // exactly (a resampling draws random numbers, so computing a result again
  // would not give the same belief); without, in a direct-mapped table
  // whose later results take the slot of earlier ones: computing a result
  // again gives the same interned belief, so a lost entry costs only time,
  // and a long run (whose every update is at a new time) keeps no memo that
  // grows with it.
  std::unordered_map<std::tuple<const void*, T, Num>, Belief<W>, KeyHash, KeyEq> act_cache_, obs_cache_;
  struct Slot {
    bool full = false;
    const void* b = nullptr;
    T g = nullptr;
    Num t;
    Belief<W> r = nullptr;
  };
  static constexpr unsigned kMemoBits = 8;
  std::vector<Slot> act_memo_, obs_memo_;
  Slot& memo_slot(std::vector<Slot>& m, const std::tuple<const void*, T, Num>& k) {
    if (m.empty()) m.resize(size_t(1) << kMemoBits);
    return m[(KeyHash()(k) * 0x9e3779b97f4a7c15ull) >> (64 - kMemoBits)];
  }
  std::unordered_map<std::pair<const void*, T>, W, PairHash> bel_cache_;
};

// bel/btest in formulas, answered from one belief state.
template <class W>
class View : public semantics::BeliefView {
 public:
  View(Updater<W>& u, Belief<W> b) : u_(u), b_(b) {}
  Num bel(T formula) const override { return u_.bel_num(b_, formula); }

 private:
  Updater<W>& u_;
  Belief<W> b_;
};

}  // namespace pg::belief
