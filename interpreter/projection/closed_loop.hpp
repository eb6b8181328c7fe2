// Closed-loop projection of belief-based programs (LANGUAGE.md §6): the
// world (kernel and process models, with priority) and the controller (the
// main program, whose bel/btest tests read its own belief state) run as
// withPol(kernelProc, Main); the controller's belief is updated from its own
// actions, the clock's tUpdates and the world's replies.
#pragma once
#include <vector>

#include <memory>

#include "belief/belief.hpp"
#include "projection/exact.hpp"
#include "projection/report.hpp"
#include "projection/solve.hpp"

namespace pg::projection {

// The program of a closed-loop configuration: $closedLoop(World, Controller),
// a withPol under a name of its own (the engine's withPol rule turns it), so
// that a controller that is itself a withPol is never taken for the pair.
T closed_program(T world, T controller);
bool is_closed_program(T p);

template <class W>
class ClosedStepper : public Stepper {
 public:
  ClosedStepper(semantics::Engine& e, belief::Updater<W>& u, const SolveOptions& so = solve_options(Limits{}))
      : e_(e), u_(u), so_(so) {}
  // c.prog is $closedLoop(World, Controller) (a withPol(World, Controller)
  // from a caller is taken as the pair); c.aux the controller's belief.
  // The controller's choice points are decided by solver() (notes in the resolution).
  Resolution resolve(const Config& c) override;
  semantics::Engine& engine() override { return e_; }
  uint64_t aux_order(const void* aux) const override {
    return aux ? static_cast<belief::Belief<W>>(aux)->id : 0;
  }
  // The solver of this stepper's choice points (made on first use).
  Solver<W>& solver() {
    if (!solver_) solver_ = std::make_unique<Solver<W>>(e_, *this, so_);
    return *solver_;
  }
  bool has_solver() const { return solver_ != nullptr; }
  // Decides the controller's Choice turn `t` (inside a solve: t.solving is
  // not empty) with belief b in state s: the decision's id (noted in `notes`)
  // and the program with the best option.
  T decide(belief::Belief<W> b, State s, const semantics::Turn& t, std::vector<uint32_t>& notes);
  // Decision-node counters of the solver into `st`.
  void add_solve_stats(Stats& st) const {
    if (!solver_) return;
    st.decision_nodes = solver_->decision_nodes();
    st.memo_hits = solver_->memo_hits();
  }

 private:
  semantics::Engine& e_;
  belief::Updater<W>& u_;
  SolveOptions so_;
  std::unique_ptr<Solver<W>> solver_;
};

// The starting configurations of a closed loop: one per initial situation,
// all sharing the prior belief.
template <class W>
std::vector<Start> closed_loop_starts(belief::Updater<W>& u, const std::vector<std::pair<Num, State>>& init, T prog);

// Exact (or naive) closed-loop projection of `prog` = withPol(kernelProc, Main).
template <class W>
Report project_closed_loop(semantics::Engine& e, const std::vector<std::pair<Num, State>>& init, T prog,
                           const Limits& lim, const std::vector<QuerySpec>& qs, bool naive, bool exact);

}  // namespace pg::projection

namespace pg::projection {

// Projection of program P from a belief state (the REPL's project(P)): from
// each configuration (s, ll) of the belief, P runs against the process
// models ll as withPol(ll, P); if P uses bel/btest, closed loop with the
// controller's belief starting at b.
template <class W>
Report project_from_belief(semantics::Engine& e, belief::Updater<W>& u, belief::Belief<W> b, T prog,
                           bool closed, const Limits& lim, const std::vector<QuerySpec>& qs, bool exact);

}  // namespace pg::projection

namespace pg::projection {

// Exact projection with `threads` workers, one initial situation at a time
// (configurations of different initial situations are not merged with each
// other). The parts are added in the order of the initial situations, so the
// result is the same bit for bit for any number of threads.
template <class W>
Report project_exact_threads(const domain::Domain& d, const std::vector<std::pair<Num, State>>& init, T prog,
                             bool closed, const Limits& lim, const std::vector<QuerySpec>& qs, unsigned threads,
                             bool exact);

}  // namespace pg::projection
