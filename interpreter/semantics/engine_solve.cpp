// The turns of LANGUAGE.md §8: solve(P, H, U) begins by fixing its horizon
// end; its running form '$solving'(P, HorizonEnd, U) turns P, caps P's waits
// at the horizon end and ends there; a choice point ndet / pickBest reports
// its options for the driver to decide (a Choice turn), like a silent step.
#include "ast/printer.hpp"
#include "semantics/engine.hpp"

namespace pg::semantics {

using ast::show;

void Engine::turn_solve(T p, State s, int depth, Turn& r) {
  if (rel_) throw RelativeFallback{};  // horizon ends are absolute times
  const ast::Names& n = ast::names();
  if (p->op == Op::Solve) {
    Num h = number_value(p->arg(1), s);
    if (h.is_nan() || h.sign() < 0)
      fail(p, "the horizon " + h.to_string() + " of 'solve' ('" + show(p->arg(1)) + "') must be a number >= 0");
    T args[3] = {p->arg(0), ast::number(s->start + h), p->arg(2)};
    r.kind = TurnKind::Silent;
    r.prog = ast::compound(n.solving, args);
    r.entered = r.prog;
    return;
  }
  T end = p->arg(1);
  auto wrap = [&](T body) {
    T args[3] = {body, end, p->arg(2)};
    return ast::compound(n.solving, args);
  };
  turn_rec(p->arg(0), s, depth + 1, true, r);  // Final(P) was found false by the caller
  switch (r.kind) {
    case TurnKind::Done:  // unreachable: P is not final
      r.kind = TurnKind::Silent;
      r.prog = n.t_nil;
      return;
    case TurnKind::Silent:
      r.prog = wrap(r.prog);
      return;
    case TurnKind::Step:
      for (int i = 0; i < r.n; ++i) r.br[i].prog = wrap(r.br[i].prog);
      return;
    case TurnKind::Choice:
      if (!r.solving.empty()) fail(p, "'solve' may not nest");
      for (T& o : r.options) {
        o = wrap(o);
        r.solving.push_back(o);
      }
      r.solving_at = p;
      return;
    case TurnKind::Wait: {
      const Num& e = end->num;
      if (s->start >= e) {  // the clock has reached the horizon end: solve ends, P is dropped
        r = Turn{};
        r.kind = TurnKind::Silent;
        r.prog = n.t_nil;
        return;
      }
      if (!r.wake || e < *r.wake) r.wake = e;  // the clock stops at the horizon end
      return;
    }
  }
}

void Engine::turn_choice(T p, State s, Turn& r) {
  r.kind = TurnKind::Choice;
  r.choice = p;
  if (p->op == Op::Ndet) {
    if (p->arity == 2) {
      r.options = {p->arg(0), p->arg(1)};
    } else if (!ast::list_elems(p->arg(0), r.options)) {
      fail(p, "expected ndet([P1, ..., Pn]) or ndet(P1, P2), got '" + show(p) + "'");
    }
    r.labels = r.options;
  } else {
    T b = p->arg(0);
    if (b->op != Op::Colon || !b->arg(0)->is_var()) fail(p, "expected pickBest(X : Domain, Program)");
    auto elems = d_.domain_elems(b->arg(1));
    if (!elems) elems = d_.domain_elems(value(b->arg(1), s));
    if (!elems) fail(b->arg(1), "unknown domain '" + show(b->arg(1)) + "'");
    for (T e : *elems) r.options.push_back(ast::subst1(p->arg(1), b->arg(0)->name, e));
    r.labels = *elems;
  }
  if (r.options.empty()) fail(p, "the choice point '" + show(p).substr(0, 60) + "' has no options");
}

}  // namespace pg::semantics
