// World states: the value of every fluent plus the time `start`, interned so
// that equal states are the same pointer. Only non-default values are stored.
#pragma once
#include <utility>
#include <vector>

#include "ast/term.hpp"
#include "domain/domain.hpp"

namespace pg::semantics {

using ast::T;
using support::Num;

// The fluent part of a state, interned on its own so that states that differ
// only in `start` share it (a jump to the next time point copies nothing).
struct FluentsNode {
  std::vector<std::pair<T, T>> kv;  // (fluent key, value), sorted by key id, no defaults
  size_t hash = 0;
  uint64_t id = 0;
  mutable bool marked = false;
};
using Fluents = const FluentsNode*;

struct StateNode {
  Num start;
  Fluents fl = nullptr;
  size_t hash = 0;
  uint64_t id = 0;  // 64 bits: never wraps
  mutable bool marked = false;  // reachable, during a collection
  // (fluent key, value), sorted by key id, no defaults
  const std::vector<std::pair<T, T>>& kv() const { return fl->kv; }
};
using State = const StateNode*;

// Interns a state; `kv` need not be sorted; entries whose value is the
// fluent's default are dropped.
State make_state(const domain::Domain& d, Num start, std::vector<std::pair<T, T>> kv);
// The value of fluent key `key` in `s`.
T value_of(const domain::Domain& d, State s, T key);
// The value of fluent key `key` in the fluent part `f` (not recorded in a
// ReadLog: for the caches that answer without a state).
T value_in(const domain::Domain& d, Fluents f, T key);
// `s` with start = t.
State with_start(State s, Num t);
// The state of fluents `f` at time t.
State state_at(Fluents f, const Num& t);
// `s` with the given assignments applied simultaneously (later ones win).
State with_updates(const domain::Domain& d, State s, const std::vector<std::pair<T, T>>& updates);
// The fluent part `f` with `delta` applied: (key, value) pairs sorted by key
// id, one per key; a value equal to the key's default removes the key.
Fluents fluents_with(const domain::Domain& d, Fluents f, const std::vector<std::pair<T, T>>& delta);
// The entries in which `to` differs from `from`, as such a delta (a key that
// `to` lacks gets its default).
void fluents_delta(const domain::Domain& d, Fluents from, Fluents to, std::vector<std::pair<T, T>>& out);

// Recording the fluent reads of a computation (the footprint cache of
// projection/stepper.cpp): while the calling thread has a log, value_of
// appends (state, key, value), and with_updates appends each key it assigns
// with the value it replaces (a write depends on what it overwrites: the
// same delta applied to a state that differs there would give another
// result than the assignment).
struct ReadLog {
  struct Read {
    State s;
    T key;
    T value;
  };
  std::vector<Read> reads;
};
inline thread_local ReadLog* tl_read_log = nullptr;

// Live interned states (created minus collected).
size_t interned_states();

// A private generation of states for a worker thread, alongside
// ast::private_begin (same rules).
void private_begin();
void private_end();

// Both private generations (terms and states) for the lifetime of a worker;
// declare it before the worker's Engine so that it ends last.
// Nested inside another one it does nothing (the outer one owns the terms).
class PrivateGeneration {
 public:
  PrivateGeneration() : owner_(!ast::in_private()) {
    if (!owner_) return;
    ast::private_begin();
    private_begin();
  }
  ~PrivateGeneration() {
    if (!owner_) return;
    private_end();
    ast::private_end();
  }
  PrivateGeneration(const PrivateGeneration&) = delete;
  PrivateGeneration& operator=(const PrivateGeneration&) = delete;

 private:
  bool owner_;
};

// Collection of states no longer used, alongside ast::gc (same rules: states
// interned while the scope is open are young; sweep frees the unmarked ones).
namespace state_gc {
bool open();
void close();
size_t young_count();
// Marks s and the young terms in it.
void mark(State s);
// Marks a fluent part and the young terms in it.
void mark(Fluents f);
// Marks every young state whose start is t or later (a run's collection:
// the states of its current time point and after, whoever holds them).
void mark_from(const Num& t);
bool dead(State s);
size_t sweep();
}  
}  // namespace pg::semantics
