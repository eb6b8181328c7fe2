// The Engine: exact wake times of tests on 'start' (LANGUAGE.md §4, Time).
#include "semantics/engine.hpp"

#include <algorithm>
#include <cmath>

#include "ast/occurrence.hpp"
#include "semantics/engine_detail.hpp"

namespace pg::semantics {

using namespace detail;

// ---------------------------------------------------------------- wake times

bool Engine::linear(T e, State s, Num& a, Num& b) {
  switch (e->op) {
    case Op::Start:
      a = Num(1);
      b = Num(0);
      return true;
    case Op::Add:
    case Op::Sub: {
      Num a1, b1, a2, b2;
      if (!linear(e->arg(0), s, a1, b1) || !linear(e->arg(1), s, a2, b2)) return false;
      if (e->op == Op::Add) {
        a = a1 + a2;
        b = b1 + b2;
      } else {
        a = a1 - a2;
        b = b1 - b2;
      }
      return true;
    }
    case Op::Minus: {
      Num a1, b1;
      if (!linear(e->arg(0), s, a1, b1)) return false;
      a = -a1;
      b = -b1;
      return true;
    }
    case Op::Mul: {
      Num a1, b1, a2, b2;
      if (!linear(e->arg(0), s, a1, b1) || !linear(e->arg(1), s, a2, b2)) return false;
      if (!a1.is_zero() && !a2.is_zero()) fail(e, "cannot compute a wake time: '" + show(e) + "' is not linear in 'start'");
      a = a1 * b2 + a2 * b1;
      b = b1 * b2;
      return true;
    }
    case Op::Div: {
      Num a1, b1, a2, b2;
      if (!linear(e->arg(0), s, a1, b1) || !linear(e->arg(1), s, a2, b2)) return false;
      if (!a2.is_zero()) fail(e, "cannot compute a wake time: '" + show(e) + "' divides by an expression of 'start'");
      if (b2.is_zero()) fail(e, "division by zero in '" + show(e) + "'");
      a = a1 / b2;
      b = b1 / b2;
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
  if (!v->is_num()) return false;
  a = Num(0);
  b = v->num;
  return true;
}

void Engine::collect_thresholds(T f, State s, std::vector<Num>& out) {
  if (f->kind != Kind::Compound) return;
  switch (f->op) {
    case Op::Eq:
    case Op::Neq:
    case Op::Lt:
    case Op::Le:
    case Op::Gt:
    case Op::Ge: {
      Num a1, b1, a2, b2;
      if (!linear(f->arg(0), s, a1, b1) || !linear(f->arg(1), s, a2, b2)) return;
      Num a = a1 - a2, b = b1 - b2;
      if (a.is_zero()) return;
      out.push_back(-b / a);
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

std::optional<Num> Engine::wake(T f, State s) {
  std::vector<Num> th;
  collect_thresholds(f, s, th);
  const Num now = s->start;
  // Thresholds at or before now, and infinite or undefined ones (an overflow):
  // a test that could hold only at infinity never wakes.
  th.erase(std::remove_if(th.begin(), th.end(),
                          [&](const Num& x) { return x.is_nan() || !std::isfinite(x.to_double()) || x <= now; }),
           th.end());
  std::sort(th.begin(), th.end(), [](const Num& a, const Num& b) { return a < b; });
  th.erase(std::unique(th.begin(), th.end(), [](const Num& a, const Num& b) { return a == b; }), th.end());
  auto open_error = [&](const Num& from) {
    fail(f, "'" + show(f) + "' becomes true only after " + from.to_string() +
                " (an open interval), so it has no earliest wake time; use '>=' or '=<' instead of '>' or '<'");
  };
  Num prev = now;
  for (const Num& t : th) {
    Num mid = (prev + t) / Num(2);
    if (holds_at(f, s, &mid)) open_error(prev);
    if (holds_at(f, s, &t)) return t;
    prev = t;
  }
  Num after = prev + Num(1);
  if (holds_at(f, s, &after)) open_error(prev);
  return std::nullopt;
}

}  // namespace pg::semantics
