// The Engine: Final(δ, s) and the scheduler's turn(δ, s) of LANGUAGE.md §4.
#include "semantics/engine.hpp"

#include <algorithm>
#include <cmath>

#include "ast/occurrence.hpp"
#include "semantics/engine_detail.hpp"

namespace pg::semantics {

using namespace detail;

bool Engine::final(T prog, State s) { return final_rec(prog, s, 0); }

bool Engine::final_rec(T p, State s, int depth) {
  Context here(*this, p);
  if (depth > kMaxRecursion)
    throw RuntimeError{recursion_loc(p), "no progress: '" + show(p).substr(0, 60) + "' recurses more than " +
                                             std::to_string(kMaxRecursion) +
                                             " levels without an action (a recursive procedure with no action in it?)"};
  switch (p->op) {
    case Op::Nil:
    case Op::Print:
      return true;
    case Op::Cons:
      return final_rec(p->arg(0), s, depth + 1) && final_rec(p->arg(1), s, depth + 1);
    case Op::If:
      if (holds(p->arg(0), s)) return final_rec(p->arg(1), s, depth + 1);
      return p->arity == 2 || final_rec(p->arg(2), s, depth + 1);
    case Op::While:
      return !holds(p->arg(0), s) || final_rec(p->arg(1), s, depth + 1);
    case Op::WithPol:
      return final_rec(p->arg(1), s, depth + 1);
    case Op::Conc:
      return final_rec(p->arg(0), s, depth + 1) && final_rec(p->arg(1), s, depth + 1);
    case Op::Solve:
    case Op::Solving:
      return final_rec(p->arg(0), s, depth + 1);
    case Op::Ndet:
    case Op::PickBest:  // decided when turned to, never final before
      return false;
    case Op::Let: {
      // A body that starts with a test, a prob or an action is never final,
      // whatever the variable's value: no need to substitute (waitTime).
      T body = p->arg(1);
      while (body->op == Op::Cons) body = body->arg(0);
      if (body->op == Op::Test || body->op == Op::Prob || is_action(body)) return false;
      T b = p->arg(0);
      T v = value_rel(b->arg(1), s);
      return final_rec(ast::subst1(p->arg(1), b->arg(0)->name, v), s, depth + 1);
    }
    case Op::Foreach: {
      T b = p->arg(0);
      auto elems = d_.domain_elems(b->arg(1));
      if (!elems) return false;
      for (T e : *elems)
        if (!final_rec(ast::subst1(p->arg(1), b->arg(0)->name, e), s, depth + 1)) return false;
      return true;
    }
    case Op::Test:
    case Op::Prob:
      return false;
    case Op::User: case Op::True: case Op::False: case Op::And: case Op::Or: case Op::Neg:
    case Op::Implies: case Op::Equiv: case Op::Eq: case Op::Neq: case Op::Lt: case Op::Le:
    case Op::Gt: case Op::Ge: case Op::Some: case Op::All: case Op::Bel: case Op::BTest:
    case Op::Add: case Op::Sub: case Op::Mul: case Op::Div: case Op::Minus: case Op::Colon:
    case Op::Assign: case Op::Start: case Op::Reg: case Op::Send: case Op::Reply: case Op::TUpdate:
    case Op::TossHead: case Op::TossTail: case Op::SetF: case Op::ClipF: case Op::AssignF:
      break;
  }
  if (!(p->is_atom() || p->is_compound())) fail(p, "'" + show(p) + "' is not a program");
  if (is_action(p)) return false;
  return final_rec(expand_call(p), s, depth + 1);
}

void Engine::prints_of(T p, State s, std::vector<T>& out) {
  switch (p->op) {
    case Op::Print:
      out.push_back(p);
      return;
    case Op::Cons:
      prints_of(p->arg(0), s, out);
      prints_of(p->arg(1), s, out);
      return;
    case Op::If:
      if (holds(p->arg(0), s))
        prints_of(p->arg(1), s, out);
      else if (p->arity == 3)
        prints_of(p->arg(2), s, out);
      return;
    case Op::While:
      if (holds(p->arg(0), s)) prints_of(p->arg(1), s, out);  // final: its body is
      return;
    case Op::Let: {
      T b = p->arg(0);
      if (b->op != Op::Eq || !b->arg(0)->is_var()) return;
      prints_of(ast::subst1(p->arg(1), b->arg(0)->name, value_rel(b->arg(1), s)), s, out);
      return;
    }
    case Op::Foreach: {
      T b = p->arg(0);
      auto elems = d_.domain_elems(b->arg(1));
      if (elems)
        for (T e : *elems) prints_of(ast::subst1(p->arg(1), b->arg(0)->name, e), s, out);
      return;
    }
    case Op::Conc:
      prints_of(p->arg(0), s, out);
      prints_of(p->arg(1), s, out);
      return;
    case Op::WithPol:  // final when B is; A's prints were not passed
      prints_of(p->arg(1), s, out);
      return;
    case Op::Solve:
    case Op::Solving:
      prints_of(p->arg(0), s, out);
      return;
    case Op::Nil:
    case Op::Test:
    case Op::Prob:
    case Op::Ndet:
    case Op::PickBest:
      return;
    case Op::User: case Op::True: case Op::False: case Op::And: case Op::Or: case Op::Neg:
    case Op::Implies: case Op::Equiv: case Op::Eq: case Op::Neq: case Op::Lt: case Op::Le:
    case Op::Gt: case Op::Ge: case Op::Some: case Op::All: case Op::Bel: case Op::BTest:
    case Op::Add: case Op::Sub: case Op::Mul: case Op::Div: case Op::Minus: case Op::Colon:
    case Op::Assign: case Op::Start: case Op::Reg: case Op::Send: case Op::Reply: case Op::TUpdate:
    case Op::TossHead: case Op::TossTail: case Op::SetF: case Op::ClipF: case Op::AssignF:
      break;
  }
  if ((p->is_atom() || p->is_compound()) && !is_action(p) && d_.proc(p->name, p->arity))
    prints_of(expand_call(p), s, out);
}

Turn Engine::turn(T prog, State s) {
  Turn r;
  turn_rec(prog, s, 0, false, r);
  return r;
}

// Writes turn(p, s) into r (which starts as a default Turn); sequences and
// parallel programs rewrite their part's result in place.
void Engine::turn_rec(T p, State s, int depth, bool not_final, Turn& r) {
  Context here(*this, p);
  if (depth > kMaxRecursion)
    throw RuntimeError{recursion_loc(p), "no progress: program nested more than " + std::to_string(kMaxRecursion) +
                                             " levels deep"};
  const Names& n = names();
  // Sequences and conc decide Final from their parts below (the same
  // evaluations in the same order as Final of the whole, without repeating
  // them at every level of nesting).
  if (!not_final && p->op != Op::Cons && p->op != Op::Conc && final_rec(p, s, 0)) {
    r.kind = TurnKind::Done;
    return;
  }
  switch (p->op) {
    case Op::Test: {
      if (holds(p->arg(0), s)) {
        r.kind = TurnKind::Step;
        r.n = 1;
        r.br[0] = Branch{Num(1), n.t_nil, s, nullptr};
      } else {
        r.kind = TurnKind::Wait;
        r.wake = wake(p->arg(0), s, &r.wake_c);
      }
      return;
    }
    case Op::Prob: {
      Num pr = number_value(p->arg(0), s);
      if (pr.is_nan() || pr.sign() < 0 || pr > Num(1))
        fail(p, "probability " + pr.to_string() + " of '" + show(p->arg(0)) + "' is outside [0,1]");
      T b = p->arity == 3 ? p->arg(2) : n.t_nil;
      r.kind = TurnKind::Step;
      r.n = 0;
      if (!pr.is_zero()) r.br[r.n++] = Branch{pr, p->arg(1), s, n.t_tosshead};
      Num q = Num(1) - pr;
      if (!q.is_zero()) r.br[r.n++] = Branch{q, b, s, n.t_tosstail};
      return;
    }
    case Op::Cons: {
      T h = p->arg(0), rest = p->arg(1);
      // Final([H|R]) = Final(H) and Final(R); when H is final, turn(H) is DONE.
      bool fh = final_rec(h, s, 1);
      if (fh && !not_final && final_rec(rest, s, 1)) {
        r.kind = TurnKind::Done;
        return;
      }
      if (fh)
        r.kind = TurnKind::Done;
      else
        turn_rec(h, s, depth + 1, true, r);
      switch (r.kind) {
        case TurnKind::Done:
          r.kind = TurnKind::Silent;
          // [X] is X (see seq): keeps remaining programs canonical so they merge.
          r.prog = rest->op == Op::Cons && rest->arg(1)->op == Op::Nil ? rest->arg(0) : rest;
          if (h->op != Op::Nil) r.printed = h;  // prints_of finds any print(T) in it
          return;
        case TurnKind::Silent:
          r.prog = seq(r.prog, rest);
          return;
        case TurnKind::Step:
          for (int i = 0; i < r.n; ++i) r.br[i].prog = seq(r.br[i].prog, rest);
          return;
        case TurnKind::Choice:
          for (T& o : r.options) o = seq(o, rest);
          return;
        case TurnKind::Wait:
          return;
      }
      return;
    }
    case Op::Solve:
    case Op::Solving:
      turn_solve(p, s, depth, r);
      return;
    case Op::Ndet:
    case Op::PickBest:
      turn_choice(p, s, r);
      return;
    case Op::If: {
      r.kind = TurnKind::Silent;
      r.prog = holds(p->arg(0), s) ? p->arg(1) : (p->arity == 3 ? p->arg(2) : n.t_nil);
      return;
    }
    case Op::While: {
      r.kind = TurnKind::Silent;
      if (holds(p->arg(0), s)) {
        T tail[2] = {p, n.t_nil};
        T a[2] = {p->arg(1), ast::compound(n.cons, tail)};
        r.prog = ast::compound(n.cons, a);
      } else {
        r.prog = n.t_nil;
      }
      return;
    }
    case Op::Let: {
      T b = p->arg(0);
      if (b->op != Op::Eq || !b->arg(0)->is_var()) fail(p, "expected let(X = Expression, Program)");
      T v = value_rel(b->arg(1), s);
      r.kind = TurnKind::Silent;
      r.prog = ast::subst1(p->arg(1), b->arg(0)->name, v);
      return;
    }
    case Op::Foreach: {
      auto it = foreach_cache_.find(p);
      if (it == foreach_cache_.end()) {
        T b = p->arg(0);
        if (b->op != Op::Colon || !b->arg(0)->is_var()) fail(p, "expected foreach(X : Domain, Program)");
        auto elems = d_.domain_elems(b->arg(1));
        if (!elems) fail(b->arg(1), "unknown domain '" + show(b->arg(1)) + "'");
        std::vector<T> body;
        for (T e : *elems) body.push_back(ast::subst1(p->arg(1), b->arg(0)->name, e));
        it = foreach_cache_.emplace(p, ast::list(body)).first;
      }
      r.kind = TurnKind::Silent;
      r.prog = it->second;
      return;
    }
    case Op::WithPol:
    case Op::Conc: {
      T a = p->arg(0), b = p->arg(1);
      auto wrap = [&](T x, T y) {
        T args[2] = {x, y};
        return ast::compound(p->name, args);
      };
      // Final(conc(A,B)) = Final(A) and Final(B); when A is final, turn(A) is DONE.
      bool fa = false;
      if (p->op == Op::Conc) {
        fa = final_rec(a, s, 1);
        if (fa && !not_final && final_rec(b, s, 1)) {
          r.kind = TurnKind::Done;
          return;
        }
      }
      if (fa)
        r.kind = TurnKind::Done;
      else
        turn_rec(a, s, depth + 1, p->op == Op::Conc, r);  // conc: Final(A) was just found false
      r.second = false;
      switch (r.kind) {
        case TurnKind::Done:
          r.kind = TurnKind::Silent;
          r.prog = b;
          return;
        case TurnKind::Silent:
          r.prog = wrap(r.prog, b);
          return;
        case TurnKind::Step:
          for (int i = 0; i < r.n; ++i) r.br[i].prog = wrap(r.br[i].prog, b);
          return;
        case TurnKind::Choice:
          for (T& o : r.options) o = wrap(o, b);
          return;
        case TurnKind::Wait:
          break;
      }
      std::optional<Num> wake_a = r.wake;
      Num wake_ca = r.wake_c;
      r = Turn{};
      // Final(withPol(A,B)) = Final(B) was found false above.
      turn_rec(b, s, depth + 1, p->op == Op::WithPol, r);
      r.second = true;
      switch (r.kind) {
        case TurnKind::Done:
          // withPol: unreachable (Final(withPol) = Final(B)); conc: B has ended.
          r.kind = TurnKind::Silent;
          r.prog = a;
          return;
        case TurnKind::Silent:
          r.prog = wrap(a, r.prog);
          return;
        case TurnKind::Step:
          for (int i = 0; i < r.n; ++i) r.br[i].prog = wrap(a, r.br[i].prog);
          return;
        case TurnKind::Choice:
          for (T& o : r.options) o = wrap(a, o);
          return;
        case TurnKind::Wait:
          break;
      }
      if (wake_a && r.wake) {
        // The earlier of the two (the first on a tie), compared as numbers
        // linear in now so that relative mode knows when the answer holds.
        TNum x{wake_ca, *wake_a - wake_ca * s->start}, y{r.wake_c, *r.wake - r.wake_c * s->start};
        if (t_cmp(y, x, s, false) < 0) return;
        r.wake = wake_a;
        r.wake_c = wake_ca;
      } else if (wake_a) {
        r.wake = wake_a;
        r.wake_c = wake_ca;
      }
      return;
    }
    case Op::User: case Op::Nil: case Op::Print: case Op::True: case Op::False: case Op::And:
    case Op::Or: case Op::Neg: case Op::Implies: case Op::Equiv: case Op::Eq: case Op::Neq:
    case Op::Lt: case Op::Le: case Op::Gt: case Op::Ge: case Op::Some: case Op::All: case Op::Bel:
    case Op::BTest: case Op::Add: case Op::Sub: case Op::Mul: case Op::Div: case Op::Minus:
    case Op::Colon: case Op::Assign: case Op::Start: case Op::Reg: case Op::Send: case Op::Reply:
    case Op::TUpdate: case Op::TossHead: case Op::TossTail: case Op::SetF: case Op::ClipF:
    case Op::AssignF:
      break;
  }
  if (!(p->is_atom() || p->is_compound())) fail(p, "'" + show(p) + "' is not a program");
  if (is_action(p)) {
    T g = ground_action(p, s);
    if (poss(g, s)) {
      r.kind = TurnKind::Step;
      r.n = 1;
      r.br[0] = Branch{Num(1), n.t_nil, apply(g, s), g};
    } else {
      r.kind = TurnKind::Wait;
    }
    return;
  }
  r.kind = TurnKind::Silent;
  r.prog = expand_call(p);
}

}  // namespace pg::semantics
