// Collection of the terms and states that no configuration uses any more,
// between time points of an exact projection (projection/exact.cpp) and
// between the classes of exact projection by class (projection/partition.cpp).
#pragma once
#include <algorithm>

#include "ast/term.hpp"
#include "projection/stepper.hpp"
#include "semantics/state.hpp"

namespace pg::projection {

// In exact projection the roots are the agenda (the configurations of later
// time points), the end states and the stepper's caches; the time point just
// finished is gone. Between classes only the stepper's caches are. Off when
// the stepper holds terms of its own (closed loop) or threads are on.
class Collection {
 public:
  Collection(bool want, size_t min, const Stepper& st) : st_(st), min_(std::max<size_t>(min, 1)), threshold_(min_) {
    if (!want || min == 0 || !ast::gc::open()) return;
    if (!semantics::state_gc::open()) {
      ast::gc::close();
      return;
    }
    on_ = true;
  }
  ~Collection() {
    if (!on_) return;
    ast::gc::close();
    semantics::state_gc::close();
  }
  Collection(const Collection&) = delete;
  bool on() const { return on_; }
  Collection& operator=(const Collection&) = delete;
  // Due when the young generation outgrew the threshold and the live
  // configurations and the stepper's cached terms (which marking visits)
  // are fewer than the young terms.
  bool due(uint64_t live) const {
    size_t young = ast::gc::young_count() + semantics::state_gc::young_count();
    return on_ && young > threshold_ && young > 2 * (live + st_.gc_roots());
  }
  void mark(const Config& c) {
    ast::gc::mark(c.prog);
    semantics::state_gc::mark(c.s);
  }
  void mark(State s) { semantics::state_gc::mark(s); }
  // A configuration held as its program and fluent part (the exact
  // driver's compact keys: its state is made when it is resolved).
  void mark(T prog, semantics::Fluents f) {
    ast::gc::mark(prog);
    semantics::state_gc::mark(f);
  }
  // Frees what was not marked; the next collection waits until the young
  // generation has doubled (at least min_, and at least the size of the
  // intern tables), so the cost stays linear.
  size_t sweep(Stepper& st) {
    st.prune_dead();
    size_t freed = semantics::state_gc::sweep();
    freed += ast::gc::sweep();
    // A sweep rebuilds the intern tables (old entries too): it waits for at
    // least as many young ones as the tables hold, scaled by min_ / 4096 (the
    // default), so that tests that set min_ small to collect often still do
    // (whatever the tables hold from earlier tests in the same process).
    const size_t tables = semantics::interned_states() + ast::interned_count();
    const size_t floor = min_ >= kDefaultMin ? tables : tables / kDefaultMin * min_;
    threshold_ = std::max({min_, 2 * (ast::gc::young_count() + semantics::state_gc::young_count()), floor});
    return freed;
  }

 private:
  static constexpr size_t kDefaultMin = 4096;  // Limits::collect_min's default
  const Stepper& st_;
  bool on_ = false;
  size_t min_, threshold_;
};

}  // namespace pg::projection
