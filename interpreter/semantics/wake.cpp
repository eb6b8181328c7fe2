// The Engine: exact wake times of tests on 'start' (LANGUAGE.md §4, Time).
#include "semantics/engine.hpp"

#include <algorithm>
#include <cmath>

#include "ast/occurrence.hpp"
#include "semantics/engine_detail.hpp"

namespace pg::semantics {

using namespace detail;

// ---------------------------------------------------------------- wake times

// e as a * start + b, where start is the time tested (LANGUAGE.md §4, Time)
// and b a number linear in the configuration's own time (relative mode).
bool Engine::linear(T e, State s, Num& a, TNum& b) {
  switch (e->op) {
    case Op::Start:
      a = Num(1);
      b = TNum{Num(0), Num(0)};
      return true;
    case Op::Add:
    case Op::Sub: {
      Num a1, a2;
      TNum b1, b2;
      if (!linear(e->arg(0), s, a1, b1) || !linear(e->arg(1), s, a2, b2)) return false;
      if (e->op == Op::Add) {
        a = a1 + a2;
        b = t_add(b1, b2, s, false);
      } else {
        a = a1 - a2;
        b = t_add(b1, b2, s, true);
      }
      return true;
    }
    case Op::Minus: {
      Num a1;
      TNum b1;
      if (!linear(e->arg(0), s, a1, b1)) return false;
      a = -a1;
      b = t_neg(b1);
      return true;
    }
    case Op::Mul: {
      Num a1, a2;
      TNum b1, b2;
      if (!linear(e->arg(0), s, a1, b1) || !linear(e->arg(1), s, a2, b2)) return false;
      if (!a1.is_zero() && !a2.is_zero()) fail(e, "cannot compute a wake time: '" + show(e) + "' is not linear in 'start'");
      // A coefficient of start times a relative constant would depend on now.
      if (!a1.is_zero() && !b2.c.is_zero()) depends_on_now();
      if (!a2.is_zero() && !b1.c.is_zero()) depends_on_now();
      a = a1 * abs_of(b2, s) + a2 * abs_of(b1, s);
      b = t_mul(b1, b2, s);
      return true;
    }
    case Op::Div: {
      Num a1, a2;
      TNum b1, b2;
      if (!linear(e->arg(0), s, a1, b1) || !linear(e->arg(1), s, a2, b2)) return false;
      if (!a2.is_zero()) fail(e, "cannot compute a wake time: '" + show(e) + "' divides by an expression of 'start'");
      if (!b2.c.is_zero()) depends_on_now();
      Num d = abs_of(b2, s);
      if (d.is_zero()) fail(e, "division by zero in '" + show(e) + "'");
      a = a1 / d;
      if (!t_div(b1, TNum{Num(0), d}, s, b)) fail(e, "division by zero in '" + show(e) + "'");
      return true;
    }
    case Op::User: case Op::Nil: case Op::Cons: case Op::Test: case Op::If: case Op::While:
    case Op::Prob: case Op::WithPol: case Op::Conc: case Op::Let: case Op::Foreach: case Op::Print:
    case Op::Solve: case Op::Solving: case Op::Ndet: case Op::PickBest: case Op::True:
    case Op::False: case Op::And: case Op::Or: case Op::Neg: case Op::Implies: case Op::Equiv:
    case Op::Eq: case Op::Neq: case Op::Lt: case Op::Le: case Op::Gt: case Op::Ge: case Op::Some:
    case Op::All: case Op::Bel: case Op::BTest: case Op::Colon: case Op::Assign: case Op::Reg:
    case Op::Send: case Op::Reply: case Op::TUpdate: case Op::TossHead: case Op::TossTail:
    case Op::SetF: case Op::ClipF: case Op::AssignF:
      break;
  }
  T v = value_at(e, s, nullptr);
  a = Num(0);
  if (is_now(v)) {
    b = TNum{Num(1), v->arg(0)->num};
    return true;
  }
  if (!v->is_num()) return false;
  b = TNum{Num(0), v->num};
  return true;
}

void Engine::collect_thresholds(T f, State s, std::vector<TNum>& out) {
  if (f->kind != Kind::Compound) return;
  switch (f->op) {
    case Op::Eq:
    case Op::Neq:
    case Op::Lt:
    case Op::Le:
    case Op::Gt:
    case Op::Ge: {
      Num a1, a2;
      TNum b1, b2;
      if (!linear(f->arg(0), s, a1, b1) || !linear(f->arg(1), s, a2, b2)) return;
      Num a = a1 - a2;
      TNum b = t_add(b1, b2, s, true);
      if (a.is_zero()) return;
      TNum th;
      t_div(t_neg(b), TNum{Num(0), a}, s, th);
      out.push_back(th);
      return;
    }
    case Op::Some:
    case Op::All: {
      T b = f->arg(0);
      if (b->op == Op::Colon && b->arg(0)->is_var()) {
        auto elems = d_.domain_elems(b->arg(1));
        if (elems)
          for (T e : *elems) collect_thresholds(ast::subst1(f->arg(1), b->arg(0)->name, e), s, out);
      }
      return;
    }
    case Op::And:
    case Op::Or:
    case Op::Neg:
    case Op::Implies:
    case Op::Equiv:
      for (T a : f->args()) collect_thresholds(a, s, out);
      return;
    case Op::User: case Op::Nil: case Op::Cons: case Op::Test: case Op::If: case Op::While:
    case Op::Prob: case Op::WithPol: case Op::Conc: case Op::Let: case Op::Foreach: case Op::Print:
    case Op::Solve: case Op::Solving: case Op::Ndet: case Op::PickBest: case Op::True:
    case Op::False: case Op::Bel: case Op::BTest: case Op::Add: case Op::Sub: case Op::Mul:
    case Op::Div: case Op::Minus: case Op::Colon: case Op::Assign: case Op::Start: case Op::Reg:
    case Op::Send: case Op::Reply: case Op::TUpdate: case Op::TossHead: case Op::TossTail:
    case Op::SetF: case Op::ClipF: case Op::AssignF:
      return;
  }
}

std::optional<Num> Engine::wake(T f, State s, Num* coef) {
  std::vector<TNum> th;
  collect_thresholds(f, s, th);
  const TNum now = now_of(s, nullptr);
  // Thresholds at or before now, and infinite or undefined ones (an overflow):
  // a test that could hold only at infinity never wakes.
  th.erase(std::remove_if(th.begin(), th.end(),
                          [&](const TNum& x) {
                            Num v = abs_of(x, s);
                            return v.is_nan() || !std::isfinite(v.to_double()) || t_cmp(x, now, s, false) <= 0;
                          }),
           th.end());
  std::sort(th.begin(), th.end(), [&](const TNum& a, const TNum& b) { return t_cmp(a, b, s, false) < 0; });
  th.erase(std::unique(th.begin(), th.end(), [&](const TNum& a, const TNum& b) { return t_cmp(a, b, s, false) == 0; }),
           th.end());
  auto open_error = [&](const TNum& from) {
    fail(f, "'" + show(f) + "' becomes true only after " + abs_of(from, s).to_string() +
                " (an open interval), so it has no earliest wake time; use '>=' or '=<' instead of '>' or '<'");
  };
  TNum prev = now;
  for (const TNum& t : th) {
    TNum mid;
    t_div(t_add(prev, t, s, false), TNum{Num(0), Num(2)}, s, mid);
    if (holds_at(f, s, &mid)) open_error(prev);
    if (holds_at(f, s, &t)) {
      if (coef) *coef = t.c;
      return abs_of(t, s);
    }
    prev = t;
  }
  TNum after = t_add(prev, TNum{Num(0), Num(1)}, s, false);
  if (holds_at(f, s, &after)) open_error(prev);
  return std::nullopt;
}

}  // namespace pg::semantics
