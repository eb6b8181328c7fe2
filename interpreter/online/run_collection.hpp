// Collection during a simulated run (pgolog run): a long run makes new
// programs, states and beliefs at every event (the clock and the counters
// are in them), and without a collection they all stay until the process
// ends (at 10,000 inspections a quarter of the run was the heap growing:
// page faults, the tables' rehashes). The mechanism is exact projection's
// (projection/collection.hpp: ast::gc, semantics::state_gc, the engine's
// prune_dead) plus the updater's beliefs (belief::Updater::gc_*).
//
// It collects only when the run has just jumped to a new time point: the
// run then holds nothing but its configuration (the program, the world's
// state, the controller's belief); the no-progress guard has just been
// emptied; and every state and belief of an earlier time point is dead for
// good (time only moves forward in a run, so none is made again with a new
// id, which would change the order of a belief's entries).
//
// Off where the run keeps more than its configuration: particle beliefs
// (their memo is not a cache: a resampling draws random numbers), programs
// that can enter solve (the solver's memo and decisions hold beliefs and
// programs of their own), and whenever a collection scope is open already.
#pragma once
#include <algorithm>

#include "belief/belief.hpp"
#include "projection/stepper.hpp"

namespace pg::online {

// Whether a procedure, a process model or `prog` of domain `d` mentions
// solve (run_collection.cpp).
bool mentions_solve(const domain::Domain& d, ast::T prog);

template <class W>
class RunCollection {
 public:
  // min: RunOptions::collect_min (0: off).
  RunCollection(size_t min, belief::Updater<W>& u, semantics::Engine& e)
      : u_(u), e_(e), min_(min), threshold_(min) {
    if (min == 0 || !ast::gc::open()) return;
    if (!semantics::state_gc::open()) {
      ast::gc::close();
      return;
    }
    u_.gc_open();
    on_ = true;
  }
  // What is still young becomes permanent (the caller keeps the final
  // configuration).
  ~RunCollection() {
    if (!on_) return;
    u_.gc_close();
    ast::gc::close();
    semantics::state_gc::close();
  }
  RunCollection(const RunCollection&) = delete;
  RunCollection& operator=(const RunCollection&) = delete;
  bool on() const { return on_; }

  // At a new time point, with `c` the run's configuration: collects when
  // the young terms and states outgrew the threshold. Returns how many
  // terms, states and beliefs it freed.
  size_t at_new_time(const projection::Config& c) {
    if (!on_ || young() <= threshold_) return 0;
    // The states and beliefs at the new time or later are kept whoever
    // holds them (the run's own are among them; a branch not taken may
    // have moved its clock ahead with tUpdate): freed are only those of
    // earlier time points, which no later step of the run makes again.
    // Terms have no time: the run's program is what is kept of them.
    const support::Num& now = c.s->start;
    // The run's own configuration is kept whatever its times say.
    ast::gc::mark(c.prog);
    semantics::state_gc::mark(c.s);
    u_.gc_mark(static_cast<belief::Belief<W>>(c.aux));
    semantics::state_gc::mark_from(now);
    u_.gc_mark_from(now);
    size_t freed = u_.gc_sweep();
    e_.prune_dead();
    freed += semantics::state_gc::sweep();
    freed += ast::gc::sweep();
    // As exact projection's (projection/collection.hpp): the next
    // collection waits until the young generation has doubled, and for at
    // least as many young terms and states as the tables hold (a sweep may
    // rebuild them; scaled by min / 4096, the CLI's, so that tests that set
    // min small still collect often), so the cost stays linear in what the
    // run makes.
    const size_t tables = semantics::interned_states() + ast::interned_count();
    const size_t floor = min_ >= kDefaultMin ? tables : tables / kDefaultMin * min_;
    threshold_ = std::max({min_, 2 * young(), floor});
    return freed;
  }

 private:
  static constexpr size_t kDefaultMin = 4096;
  static size_t young() { return ast::gc::young_count() + semantics::state_gc::young_count(); }
  belief::Updater<W>& u_;
  semantics::Engine& e_;
  bool on_ = false;
  size_t min_, threshold_;
};

}  // namespace pg::online
