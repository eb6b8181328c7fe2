#include "semantics/walk.hpp"

#include "ast/printer.hpp"
#include "support/source.hpp"

namespace pg::semantics {

namespace {
bool in_prelude(const support::Loc& l) {
  return l.known() && support::sources().get(l.file).name.rfind("<stdlib>/", 0) == 0;
}

// The first while loop, else the first term, with a known location in prog;
// the user's code before the prelude's (the kernel runs beside every plan
// with processes).
support::Loc loop_of(const Engine& e, T prog, std::string& what) {
  support::Loc any, loop, prelude_any, prelude_loop;
  std::string any_what, prelude_what;
  std::vector<T> stack{prog};
  while (!stack.empty()) {
    T t = stack.back();
    stack.pop_back();
    support::Loc l = t->is_compound() ? ast::loc_of(t) : support::Loc{};
    if (l.known()) {
      bool pre = in_prelude(l);
      support::Loc& lp = pre ? prelude_loop : loop;
      support::Loc& ap = pre ? prelude_any : any;
      if (t->op == ast::Op::While && !lp.known()) lp = l;
      if (!ap.known()) {
        ap = l;
        (pre ? prelude_what : any_what) = "'" + ast::show(t).substr(0, 40) + "'";
      }
    }
    if (t->is_compound())
      for (size_t i = t->arity; i-- > 0;) stack.push_back(t->arg(i));
  }
  if (loop.known()) {
    what = "while loop";
    return loop;
  }
  if (any.known()) {
    what = any_what;
    return any;
  }
  {  // a call of a user procedure: its definition
    stack.assign(1, prog);
    while (!stack.empty()) {
      T t = stack.back();
      stack.pop_back();
      if ((t->is_atom() || t->is_compound()) && e.domain().proc(t->name, t->arity)) {
        support::Loc l = e.recursion_loc(t);
        if (l.known() && !in_prelude(l)) {
          what = "'" + ast::show(t).substr(0, 40) + "'";
          return l;
        }
      }
      if (t->op == ast::Op::Cons || t->op == ast::Op::WithPol || t->op == ast::Op::Conc)
        for (size_t i = t->arity; i-- > 0;) stack.push_back(t->arg(i));
    }
  }
  if (prelude_loop.known()) {
    what = "while loop";
    return prelude_loop;
  }
  what = prelude_any.known() ? prelude_what : "the program";
  return prelude_any;
}
}  // namespace

RuntimeError no_progress(const Engine& e, NoProgress why, T prog, const Num& time) {
  std::string what = "the program";
  support::Loc l = loop_of(e, prog, what);
  std::string at = " at time " + time.to_string();
  switch (why) {
    case NoProgress::Recurs:
      return RuntimeError{l, "no progress: " + what + " returns to the same configuration" + at +
                                 " without time passing (an infinite loop; give --max-steps N to cut such runs)"};
    case NoProgress::RecursSilent:
      return RuntimeError{l, "no progress: " + what + " returns to the same configuration" + at +
                                 " without executing an action or a test (an infinite loop)"};
    case NoProgress::TooManySteps:
      return RuntimeError{l, "no progress: " + what + " takes more than " + std::to_string(kMaxInstantSteps) +
                                 " steps" + at + " without time passing (an infinite loop? give --max-steps N to cut such runs)"};
    case NoProgress::TooManySilent:
      return RuntimeError{l, "no progress: " + what + " takes more than " + std::to_string(kMaxSilentSteps) +
                                 " silent steps" + at +
                                 " without executing an action (a recursive procedure with no action in it?)"};
  }
  return RuntimeError{l, "no progress"};
}

Walk walk(Engine& e, T prog, State s) {
  Walk w;
  CycleDetector seen;
  try {
    for (;;) {
      w.turn = e.turn(prog, s);
      if (w.turn.kind != TurnKind::Silent) {
        w.prog = prog;
        return w;
      }
      if (w.turn.printed) e.prints_of(w.turn.printed, s, w.printed);
      if (w.turn.entered) w.entered.push_back(w.turn.entered);
      prog = w.turn.prog;
      if (!seen.fresh({prog->id, 0, 0})) {
        w.error = no_progress(e, NoProgress::RecursSilent, prog, s->start);
        break;
      }
      if (seen.count() > kMaxSilentSteps) {
        w.error = no_progress(e, NoProgress::TooManySilent, prog, s->start);
        break;
      }
    }
  } catch (RuntimeError& err) {
    w.error = std::move(err);
  }
  w.prog = prog;
  return w;
}

std::optional<RuntimeError> InstantGuard::step(const Engine& e, T prog, State s, const void* aux, const Num& now) {
  if (cut_) return std::nullopt;
  if (!seen_.fresh({prog->id, s->id, reinterpret_cast<uintptr_t>(aux)})) return no_progress(e, NoProgress::Recurs, prog, now);
  if (seen_.count() > kMaxInstantSteps) return no_progress(e, NoProgress::TooManySteps, prog, now);
  return std::nullopt;
}

}  // namespace pg::semantics
