#include "projection/stepper.hpp"

#include <vector>

#include "ast/printer.hpp"

namespace pg::projection {

using semantics::RuntimeError;
using semantics::TurnKind;

uint64_t config_weight(T prog) {
  // The programs running concurrently: the leaves of the withPol / conc /
  // $closedLoop tree, looking into the running head of a sequence.
  uint64_t threads = 0;
  T stack[64];
  size_t n = 0;
  std::vector<T> more;
  auto push = [&](T p) {
    if (n < 64) stack[n++] = p;
    else more.push_back(p);
  };
  push(prog);
  while (n || !more.empty()) {
    T p;
    if (!more.empty()) {
      p = more.back();
      more.pop_back();
    } else {
      p = stack[--n];
    }
    while (p->op == ast::Op::Cons) p = p->arg(0);
    if (p->arity == 2 && (p->op == ast::Op::WithPol || p->op == ast::Op::Conc || p->name == ast::names().closed_loop)) {
      push(p->arg(0));
      push(p->arg(1));
    } else {
      ++threads;
    }
  }
  return threads > 2 ? threads - 1 : 1;
}

Resolution PlainStepper::resolve(const Config& c) {
  Resolution r;
  semantics::Walk w = semantics::walk(e_, c.prog, c.s);
  return from_walk(std::move(w), c, r);
}

Resolution& from_walk(semantics::Walk&& w, const Config& c, Resolution& r) {
  r.printed.insert(r.printed.end(), w.printed.begin(), w.printed.end());
  r.at = Config{w.prog, c.s, c.aux, c.steps};
  if (w.error) {
    r.kind = Resolution::Error;
    r.error = std::move(w.error);
    return r;
  }
  const semantics::Turn& t = w.turn;
  switch (t.kind) {
    case TurnKind::Done:
    case TurnKind::Silent:  // not returned by walk
      r.kind = Resolution::Final;
      return r;
    case TurnKind::Wait:
      if (!t.wake) {
        r.kind = Resolution::Blocked;
      } else {
        r.kind = Resolution::Jump;
        r.time = *t.wake;
        r.at.s = semantics::with_start(c.s, *t.wake);
      }
      return r;
    case TurnKind::Choice:
      r.kind = Resolution::Error;
      r.error = RuntimeError{ast::loc_of(t.choice), "the choice point '" + ast::show(t.choice).substr(0, 60) +
                                                       "' is outside 'solve': only solve(P, H, U) decides choices"};
      return r;
    case TurnKind::Step:
      r.kind = Resolution::Step;
      r.n = t.n;
      for (int i = 0; i < t.n; ++i)
        r.ch[i] = Child{t.br[i].p, Config{t.br[i].prog, t.br[i].s, c.aux, c.steps}, t.br[i].action};
      return r;
  }
  return r;
}

}  // namespace pg::projection
