#include "projection/stepper.hpp"

#include <unordered_set>

#include "ast/printer.hpp"

namespace pg::projection {

using semantics::RuntimeError;
using semantics::TurnKind;

support::Loc describe_loop(T prog, std::string& what) {
  // Prefer the first while loop or procedure call with a known location.
  std::vector<T> stack{prog};
  support::Loc any;
  while (!stack.empty()) {
    T t = stack.back();
    stack.pop_back();
    support::Loc l = t->is_compound() ? ast::loc_of(t) : support::Loc{};
    if (l.known()) {
      if (t->op == ast::Op::While) {
        what = "while loop";
        return l;
      }
      if (!any.known()) {
        any = l;
        what = "'" + ast::show(t).substr(0, 40) + "'";
      }
    }
    if (t->is_compound())
      for (size_t i = t->arity; i-- > 0;) stack.push_back(t->arg(i));
  }
  return any;
}

Resolution PlainStepper::resolve(const Config& c) {
  Resolution r;
  T prog = c.prog;
  State s = c.s;
  size_t silent = 0;
  std::unordered_set<T> seen;
  for (;;) {
    semantics::Turn t = e_.turn(prog, s);
    switch (t.kind) {
      case TurnKind::Done:
        r.kind = Resolution::Final;
        r.at = Config{prog, s, c.aux, c.steps};
        return r;
      case TurnKind::Silent:
        if (t.printed) e_.prints_of(t.printed, s, r.printed);
        prog = t.prog;
        if (++silent > 64) {
          if (!seen.insert(prog).second || silent > 1000000) {
            std::string what = "the program";
            support::Loc l = describe_loop(prog, what);
            throw RuntimeError{l, "no progress: " + what +
                                      " loops without executing an action (a recursive procedure with no action in it?)"};
          }
        }
        continue;
      case TurnKind::Wait:
        r.at = Config{prog, s, c.aux, c.steps};
        if (!t.wake) {
          r.kind = Resolution::Blocked;
        } else {
          r.kind = Resolution::Jump;
          r.time = *t.wake;
          r.at.s = semantics::with_start(s, *t.wake);
        }
        return r;
      case TurnKind::Choice:
        throw RuntimeError{ast::loc_of(t.choice), "the choice point '" + ast::show(t.choice).substr(0, 60) +
                                                      "' is outside 'solve': only solve(P, H, U) decides choices"};
      case TurnKind::Step:
        r.kind = Resolution::Step;
        r.at = Config{prog, s, c.aux, c.steps};
        r.n = t.n;
        for (int i = 0; i < t.n; ++i)
          r.ch[i] = Child{t.br[i].p, Config{t.br[i].prog, t.br[i].s, c.aux, c.steps}, t.br[i].action};
        return r;
    }
  }
}

}  // namespace pg::projection
