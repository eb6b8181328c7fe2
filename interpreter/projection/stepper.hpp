// The interface between the projection drivers (exact, naive, traces,
// sampling) and the semantics: a configuration and what happens to it next.
#pragma once
#include <functional>
#include <optional>
#include <unordered_map>
#include <vector>

#include "semantics/engine.hpp"
#include "semantics/walk.hpp"
#include "support/flat_map.hpp"

namespace pg::projection {

using ast::T;
using semantics::State;
using support::Num;

// A configuration: remaining program, world state, an opaque extra component
// (the controller's belief state in closed-loop projection; nullptr otherwise)
// and the number of STEPs taken (0 unless --max-steps is in force).
struct Config {
  T prog = nullptr;
  State s = nullptr;
  const void* aux = nullptr;
  uint32_t steps = 0;
  bool operator==(const Config& o) const {
    return prog == o.prog && s == o.s && aux == o.aux && steps == o.steps;
  }
};

// What a configuration counts towards --max-configs: 1, plus 1 for each
// program it runs concurrently beyond two (the plan beside the kernel, or
// the two branches of a conc, count once; each process model forked beside
// them adds one). A step costs time in proportion to the programs running,
// so a plan that forks processes without waiting is bounded by the limit in
// time too, not only in the number of configurations (docs/cli.md).
uint64_t config_weight(T prog);

struct ConfigHash {
  size_t operator()(const Config& c) const {
    size_t h = reinterpret_cast<size_t>(c.prog) * 0x9e3779b97f4a7c15ull;
    h ^= reinterpret_cast<size_t>(c.s) + 0x7f4a7c15 + (h << 6) + (h >> 2);
    h ^= reinterpret_cast<size_t>(c.aux) + 0x1234567 + (h << 6) + (h >> 2);
    h ^= c.steps + (h << 6) + (h >> 2);
    return h;
  }
};

struct Child {
  Num p;
  Config c;
  T action = nullptr;  // ground action of the transition (nullptr: a test)
  bool controller = false;  // closed loop: performed by the controller (else by the world)
};

// What a configuration does next, after its silent steps.
struct Resolution {
  enum Kind { Final, Blocked, Jump, Step, Error } kind = Final;
  Config at;        // the configuration after silent steps (Jump: already at the new time)
  Num time;         // Jump: the new time
  Child ch[2];
  int n = 0;        // Step: children
  std::vector<T> printed;  // print(T) terms passed during the silent steps
  std::vector<uint32_t> notes;  // solve: decisions taken and solves begun during them (projection/solve.hpp)
  std::optional<semantics::RuntimeError> error;  // Error: a mistake in the program (at: where the run was)
  // Set by Stepper::resolve_fl when it answered from a cache without
  // making states: at.s and the children's states are null, their fluent
  // parts are these (at's is at `time` for a Jump, else at the time
  // resolved; the children's at that time).
  semantics::Fluents at_fl = nullptr;
  semantics::Fluents ch_fl[2] = {nullptr, nullptr};
};

// The resolution of a walk from configuration c (into r, which may hold
// notes already): Final, Blocked, Jump to the wake time, Step, or Error.
Resolution& from_walk(semantics::Walk&& w, const Config& c, Resolution& r);

// How the whole-time-point summaries of a stepper's projections paid
// (projection/summary.hpp): they are given up once 2048 were built and
// fewer than one in eight was replayed.
struct SummaryTally {
  uint64_t hits = 0, builds = 0;
  bool given_up() const { return builds > 2048 && hits * 8 < builds; }
};

class Stepper {
 public:
  SummaryTally summary_tally;
  virtual ~Stepper() = default;
  // Resolves silent steps of c (semantics::walk) and reports its next move;
  // a mistake in the program is an Error resolution.
  virtual Resolution resolve(const Config& c) = 0;
  // resolve() of (prog, the state of fluent part fl at now, no aux, no
  // steps). A stepper that can answer it from a cache without the state
  // does, and makes no state for what it returns either (Resolution::at_fl;
  // the exact driver keeps configurations as fluent parts).
  virtual Resolution resolve_fl(T prog, semantics::Fluents fl, const Num& now) {
    return resolve(Config{prog, semantics::state_at(fl, now), nullptr, 0});
  }
  virtual semantics::Engine& engine() = 0;
  // Whether the driver may collect unused terms and states between time
  // points, marking only the configurations it holds (true when the stepper
  // keeps no terms of its own beyond the engine's caches).
  virtual bool collectable() const { return false; }
  // Drops the stepper's cached terms that the collection found dead.
  virtual void prune_dead() {}
  // About how many terms prune_dead() visits (a collection is due only when
  // the young terms outnumber them, so that its cost stays linear).
  virtual size_t gc_roots() const { return 0; }
  // A creation-order key of an aux component, for the deterministic order of
  // configurations (pointers depend on the heap layout).
  virtual uint64_t aux_order(const void* aux) const { return reinterpret_cast<uintptr_t>(aux); }
  // A configuration's program at time `now` as the absolute engine has it
  // (for display: a relative stepper's programs hold '$now'(k) terms).
  virtual T absolute(T prog, const Num& now) {
    (void)now;
    return prog;
  }
  // Whole-time-point summaries (projection/summary.hpp): whether this
  // stepper can say for which times a resolution stays the same.
  virtual bool summarizable() const { return false; }
  // Whether the last resolution resolve() returned is the same, relative to
  // the time, over an interval of times: then `valid` is narrowed to that
  // interval and, for a Jump, time_c is the coefficient of the time in its
  // wake time (the wake is time_c * now + k).
  virtual bool last_reuse(semantics::Validity& valid, Num& time_c) {
    (void)valid, (void)time_c;
    return false;
  }
};

// A configuration's program and the fluent part of its state: what a
// resolution depends on besides the time (the caches of relative mode).
struct ProgFluents {
  T prog;
  semantics::Fluents fl;
  bool operator==(const ProgFluents& o) const { return prog == o.prog && fl == o.fl; }
};
struct ProgFluentsHash {
  size_t operator()(const ProgFluents& k) const {
    return (reinterpret_cast<size_t>(k.prog) * 0x9e3779b97f4a7c15ull) ^ (reinterpret_cast<size_t>(k.fl) >> 3);
  }
};

// The plain projection stepper: turn(δ, s) repeated through silent steps.
// Relative (for exact projection, docs/architecture.md "Relative time"):
// programs hold times relative to their configuration's, and a resolution
// is cached by (program, fluents) for the times at which it is the same.
class PlainStepper : public Stepper {
 public:
  explicit PlainStepper(semantics::Engine& e, bool relative = false) : e_(e), rel_(relative) {}
  Resolution resolve(const Config& c) override;
  Resolution resolve_fl(T prog, semantics::Fluents fl, const Num& now) override;
  semantics::Engine& engine() override { return e_; }
  // Not with a belief set: bel(F) would cache young formulas in the Updater.
  bool collectable() const override { return e_.belief() == nullptr; }
  // The cached resolutions are roots of the collection (the cache is bounded).
  void prune_dead() override;
  size_t gc_roots() const override { return used_.size() + fp_used_.size(); }
  T absolute(T prog, const Num& now) override { return rel_ ? e_.absolute(prog, now) : prog; }
  bool summarizable() const override { return rel_ && collectable(); }
  // The cache entry the last resolution came from or went into.
  bool last_reuse(semantics::Validity& valid, Num& time_c) override {
    if (!last_) return false;
    valid.intersect(last_->valid);
    time_c = last_->time_c;
    return true;
  }
  // Resolutions answered from the cache, and computed (relative mode).
  uint64_t cache_hits() const { return hits_; }
  uint64_t cache_misses() const { return misses_; }
  // Of the hits, those the footprint cache answered (below).
  uint64_t footprint_hits() const { return fp_hits_; }
  // Tests: the footprint cache off (then every answer is the plain cache's
  // or a walk's).
  void set_footprints(bool on) { fp_on_ = on; }

 private:

  using Key = ProgFluents;
  using KeyHash = ProgFluentsHash;
  struct CachedChild {
    Num p;
    T prog = nullptr;
    semantics::Fluents fl = nullptr;
    T action = nullptr;
  };
  struct Entry {
    semantics::Validity valid;
    Resolution::Kind kind = Resolution::Final;
    T at_prog = nullptr;
    Num time_c, time_k;  // Jump: the new time is time_c * now + time_k
    int n = 0;
    CachedChild ch[2];
  };
  // A direct-mapped cache (a later resolution takes an earlier one's slot),
  // emptied in O(1) by a new generation; it grows while it pays.
  struct Slot {
    Key key{nullptr, nullptr};
    uint64_t gen = 0;
    Entry entry;
  };
  // Hashed by the terms' and fluent parts' ids, not their addresses: which
  // resolutions share a slot decides what is resolved again and so what is
  // interned and when a collection runs, which --stats prints; with
  // addresses it changed from run to run (address-space randomisation).
  Slot& slot(const Key& k) {
    const uint64_t h = k.prog->id * 0x9e3779b97f4a7c15ull ^ (k.fl ? k.fl->id : 0) * 0xc2b2ae3d27d4eb4full;
    return cache_[support::fmix64(h) >> (64 - cache_bits_)];
  }
  void store(const Key& k, const Entry& en);

  // The footprint cache (docs/architecture.md, "Footprints"): a resolution
  // depends on the program, the time and the fluents its walk read (a
  // fluent it assigns counts as read), not on the rest of the state. It is
  // kept under (program, the keys read, their values), with each child's
  // fluents as the change the step made, and answers a configuration whose
  // state agrees on those keys: the state's other fluents are carried over.
  // The keys a program's walks read (its shapes: one while its walks read
  // the same fluents, more where the values read decide which others are
  // read next), at most kMaxShapes per program.
  static constexpr int kMaxShapes = 4;
  struct Shapes {
    uint32_t id[kMaxShapes];
    int n = 0;
    // Footprints stored and answered for this program: a program whose
    // footprints do not pay (fewer than one answer in four after 64 stores:
    // what it reads differs every time) is left to the plain cache.
    uint32_t stores = 0, hits = 0;
    bool pays() const { return stores < 64 || hits * 4 >= stores; }
  };
  struct FpChild {
    Num p;
    T prog = nullptr;
    T action = nullptr;
    std::vector<std::pair<T, T>> delta;  // semantics::fluents_delta of the parent's and child's fluents
  };
  struct FpSlot {
    T prog = nullptr;
    uint32_t shape = 0;
    uint64_t gen = 0;
    std::vector<T> values;  // of the shape's keys, in order
    semantics::Validity valid;
    Resolution::Kind kind = Resolution::Final;
    T at_prog = nullptr;
    Num time_c, time_k;
    int n = 0;
    FpChild ch[2];
  };
  static size_t fp_hash(T prog, uint32_t shape, const std::vector<T>& values);
  // The footprint entry that answers c (nullptr: none), its children's
  // fluents then built into `en`.
  bool fp_find(T prog, semantics::Fluents fl, const Num& now, Entry& en);
  void fp_store(const Config& c, const Entry& en, const semantics::ReadLog& log);
  void fp_clear();
  support::FlatMap<T, Shapes, std::hash<T>> fp_shapes_of_;  // (probed at every resolution: open addressing)
  std::vector<std::vector<T>> fp_shapes_;
  std::vector<FpSlot> fp_;
  unsigned fp_bits_ = 0;
  uint64_t fp_gen_ = 1, fp_stores_ = 0, fp_hits_ = 0;
  bool fp_on_ = true;
  Entry fp_entry_;  // the last footprint answer (when not kept in the plain cache)
  std::vector<uint32_t> fp_used_;  // the slots stored in generation fp_gen_
  semantics::ReadLog log_;
  std::vector<T> keys_, vals_;  // scratch
  Resolution resolve_plain(const Config& c);
  Resolution resolve_absolute(const Config& c);
  // Kept out of line: the hit path's frame stays small.
  [[gnu::noinline]] Resolution from_cache(const Entry& en, const Config& c);
  [[gnu::noinline]] Resolution from_cache_fl(const Entry& en, semantics::Fluents fl, const Num& now);
  // The cache's answer for (prog, fl) at now, into last_ (nullptr: none).
  bool find_cached(const Key& key, const Num& now);
  // Relative arithmetic is exact: times that are not (doubles) or are huge
  // go the absolute way.
  static bool relative_time(const Num& now);
  // A cache that does not pay (configurations that never come back, as in
  // exact projection by class) is given up: resolutions are then only
  // computed, still relative. A root replayed from a whole-time-point
  // summary counts as a hit: summaries are made of cached resolutions, and
  // where they answer every root that comes back, the cache itself sees
  // only the configurations that are new.
  bool caching() const { return misses_ < 2048 || (hits_ + summary_tally.hits) * 8 >= misses_; }
  [[gnu::noinline]] Resolution resolve_miss(const Config& c, const Key& key, bool caching);
  semantics::Engine& e_;
  bool rel_;
  std::vector<Slot> cache_;
  std::vector<uint32_t> used_;  // the slots stored in generation cache_gen_
  unsigned cache_bits_ = 0;
  uint64_t cache_gen_ = 1, stores_ = 0;
  uint64_t hits_ = 0, misses_ = 0;
  const Entry* last_ = nullptr;  // the entry of the last resolution (nullptr: not cached)
};

// Limits shared by every driver.
struct Limits {
  std::optional<Num> horizon;
  std::optional<uint64_t> max_steps;
  std::optional<uint64_t> max_configs;
  // Keep the blocked and cut end configurations (Outcome::stuck_ends,
  // cut_ends) for --explain.
  bool explain = false;
  // Exact projection collects unused terms and states between time points
  // once this many young ones exist (then whenever their number doubles);
  // 0 turns collection off. Tests set it small to collect at every step.
  size_t collect_min = 4096;  // small: the live tables then stay in the caches
  // Tests: rebuild each time point's post-order from its roots, as when a
  // replay reaches a root not taken yet (projection/summary.hpp).
  bool rebuild_order = false;
  // Tests: each time point builds its graph anew instead of carrying the
  // last one's over (projection/exact_carry.cpp, "Carried time-point graphs").
  bool carry_graphs = true;
  // Called about every two seconds of a long exact projection with the model
  // time reached, the live configurations and the seconds so far.
  std::function<void(const Num& model_time, uint64_t live, double seconds)> on_progress;
  // Called about every two seconds while solve evaluates decision nodes
  // (projection/solve.hpp) with the nodes and memo hits so far and the seconds.
  std::function<void(uint64_t nodes, uint64_t hits, double seconds)> on_solve_progress;
};


}  // namespace pg::projection
