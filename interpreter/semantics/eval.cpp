// The Engine: values of terms and truth of formulas in a state (LANGUAGE.md §2, §4).
#include "semantics/engine.hpp"

#include <algorithm>
#include <cmath>

#include "ast/occurrence.hpp"
#include "semantics/engine_detail.hpp"

namespace pg::semantics {

using namespace detail;

// ---------------------------------------------------------------- values

T Engine::fluent_key(T t, State s, const TNum* start) {
  if (t->is_atom()) return t;
  ast::ArgBuf outbuf(t->arity);
  T* out = outbuf.data();
  bool changed = false;
  for (uint32_t i = 0; i < t->arity; ++i) {
    out[i] = value_abs(t->arg(i), s, start);
    changed = changed || out[i] != t->arg(i);
  }
  return changed ? ast::compound(t->name, std::span<const T>(out, t->arity)) : t;
}

// A term with an occurrence of its own (a query or watch read from the
// command line or the REPL) is the context of its own mistakes.
T Engine::value(T t, State s) {
  Context here(*this, t);
  return value_abs(t, s, nullptr);
}

T Engine::value_rel(T t, State s) {
  Context here(*this, t);
  return value_at(t, s, nullptr);
}

T Engine::value_abs(T t, State s, const TNum* start) {
  T v = value_at(t, s, start);
  if (!is_now(v)) return v;
  depends_on_now();
  return ast::number(s->start + v->arg(0)->num);
}
bool Engine::holds(T f, State s) {
  Context here(*this, f);
  return holds_at(f, s, nullptr);
}

Num Engine::number_value(T t, State s) {
  Context here(*this, t);
  T v = value_abs(t, s, nullptr);
  if (!v->is_num()) fail(t, "expected a number, but '" + show(t) + "' is '" + show(v) + "'");
  return v->num;
}

bool Engine::eval_num(T t, State s, const TNum* start, Num& out) {
  TNum r;
  if (!eval_tnum(t, s, start, r)) return false;
  if (!r.c.is_zero()) depends_on_now();
  out = abs_of(r, s);
  return true;
}

bool Engine::eval_tnum(T t, State s, const TNum* start, TNum& out) {
  if (t->kind == Kind::Number) {
    out = TNum{Num(0), t->num};
    return true;
  }
  if (is_now(t)) {
    out = TNum{Num(1), t->arg(0)->num};
    return true;
  }
  switch (t->op) {
    case Op::Start:
      out = now_of(s, start);
      return true;
    case Op::Add:
    case Op::Sub:
    case Op::Mul:
    case Op::Div: {
      TNum a, b;
      if (!eval_tnum(t->arg(0), s, start, a) || !eval_tnum(t->arg(1), s, start, b)) return false;
      if (t->op == Op::Add) out = t_add(a, b, s, false);
      else if (t->op == Op::Sub) out = t_add(a, b, s, true);
      else if (t->op == Op::Mul) out = t_mul(a, b, s);
      else return t_div(a, b, s, out);
      return true;
    }
    case Op::Minus: {
      TNum a;
      if (!eval_tnum(t->arg(0), s, start, a)) return false;
      out = t_neg(a);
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
  if (t->kind != Kind::Atom && t->kind != Kind::Compound) return false;
  T v = value_at(t, s, start);
  if (is_now(v)) {
    out = TNum{Num(1), v->arg(0)->num};
    return true;
  }
  if (!v->is_num()) return false;
  out = TNum{Num(0), v->num};
  return true;
}

T Engine::value_at(T t, State s, const TNum* start) {
  switch (t->kind) {
    case Kind::Number:
    case Kind::String:
      return t;
    case Kind::Var:
      fail(t, "unbound variable '" + ast::sym_name(t->name) + "'");
    case Kind::Atom:
    case Kind::Compound:
      break;
  }
  if (is_now(t)) return t;
  switch (t->op) {
    case Op::Start:
      return term_of(now_of(s, start), s);
    case Op::Nil:
    case Op::True:
    case Op::False:
      return t;
    case Op::Add:
    case Op::Sub:
    case Op::Mul:
    case Op::Div: {
      TNum r;
      if (eval_tnum(t, s, start, r)) {
        if (r.c.is_zero() && r.k.is_nan())
          fail(t, "arithmetic in '" + show(t) + "' has no defined value (NaN, e.g. inf - inf)");
        return term_of(r, s);
      }
      T a = value_abs(t->arg(0), s, start), b = value_abs(t->arg(1), s, start);
      if (!a->is_num() || !b->is_num())
        fail(t, "arithmetic on a non-number in '" + show(t) + "' ('" + show(a) + "', '" + show(b) + "')");
      if (t->op == Op::Add) return ast::number(a->num + b->num);
      if (t->op == Op::Sub) return ast::number(a->num - b->num);
      if (t->op == Op::Mul) return ast::number(a->num * b->num);
      if (b->num.is_zero()) fail(t, "division by zero in '" + show(t) + "'");
      return ast::number(a->num / b->num);
    }
    case Op::Minus: {
      TNum r;
      if (eval_tnum(t, s, start, r)) return term_of(r, s);
      T a = value_abs(t->arg(0), s, start);
      if (!a->is_num()) fail(t, "arithmetic on a non-number in '" + show(t) + "'");
      return ast::number(-a->num);
    }
    case Op::Bel: {
      if (!belief_) fail(t, "'bel' needs a belief state: use it in a program given to 'run' or in a closed-loop projection");
      return ast::number(belief_->bel(t->arg(0)));
    }
    case Op::Reg:
      return value_of(d_, s, fluent_key(t, s, start));
    case Op::Cons: {
      std::vector<T> el;
      if (!ast::list_elems(t, el)) return t;
      for (auto& e : el) e = value_abs(e, s, start);
      return ast::list(el);
    }
    case Op::User: case Op::Test: case Op::If: case Op::While: case Op::Prob: case Op::WithPol:
    case Op::Conc: case Op::Let: case Op::Foreach: case Op::Print: case Op::Solve:
    case Op::Solving: case Op::Ndet: case Op::PickBest: case Op::And: case Op::Or: case Op::Neg:
    case Op::Implies: case Op::Equiv: case Op::Eq: case Op::Neq: case Op::Lt: case Op::Le:
    case Op::Gt: case Op::Ge: case Op::Some: case Op::All: case Op::BTest: case Op::Colon:
    case Op::Assign: case Op::Send: case Op::Reply: case Op::TUpdate: case Op::TossHead:
    case Op::TossTail: case Op::SetF: case Op::ClipF: case Op::AssignF:
      if (ast::is_formula_op(t->op)) return bool_atom(holds_at(t, s, start));
      break;
  }
  if (d_.fluent(t->name, t->arity)) return value_of(d_, s, fluent_key(t, s, start));
  if (t->is_atom()) return t;
  return fluent_key(t, s, start);  // a constructor term: arguments evaluated
}

bool Engine::holds_at(T f, State s, const TNum* start) {
  switch (f->kind) {
    case Kind::Var:
      fail(f, "unbound variable '" + ast::sym_name(f->name) + "'");
    case Kind::Number:
    case Kind::String:
      fail(f, "'" + show(f) + "' is not a formula");
    case Kind::Atom: case Kind::Compound:
      break;
  }
  switch (f->op) {
    case Op::True:
      return true;
    case Op::False:
      return false;
    case Op::And:
      for (T a : f->args())
        if (!holds_at(a, s, start)) return false;
      return true;
    case Op::Or:
      for (T a : f->args())
        if (holds_at(a, s, start)) return true;
      return false;
    case Op::Neg:
      return !holds_at(f->arg(0), s, start);
    case Op::Implies:
      return !holds_at(f->arg(0), s, start) || holds_at(f->arg(1), s, start);
    case Op::Equiv:
      return holds_at(f->arg(0), s, start) == holds_at(f->arg(1), s, start);
    case Op::Eq:
    case Op::Neq: {
      TNum x, y;
      bool eq = numeric_expr(f->arg(0)) && numeric_expr(f->arg(1)) && eval_tnum(f->arg(0), s, start, x) &&
                        eval_tnum(f->arg(1), s, start, y)
                    ? t_cmp(x, y, s, true) == 0
                    : values_equal(value_abs(f->arg(0), s, start), value_abs(f->arg(1), s, start));
      return f->op == Op::Eq ? eq : !eq;
    }
    case Op::Lt:
    case Op::Le:
    case Op::Gt:
    case Op::Ge: {
      TNum x, y;
      if (eval_tnum(f->arg(0), s, start, x) && eval_tnum(f->arg(1), s, start, y)) {
        if ((x.c.is_zero() && x.k.is_nan()) || (y.c.is_zero() && y.k.is_nan()))
          fail(f, "cannot compare an undefined number (NaN) in '" + show(f) + "'");
        int c = t_cmp(x, y, s, true);
        if (f->op == Op::Lt) return c < 0;
        if (f->op == Op::Le) return c <= 0;
        if (f->op == Op::Gt) return c > 0;
        return c >= 0;
      }
      T a = value_abs(f->arg(0), s, start), b = value_abs(f->arg(1), s, start);
      if (!a->is_num() || !b->is_num())
        fail(f, "cannot compare non-numbers in '" + show(f) + "' ('" + show(a) + "', '" + show(b) + "')");
      int c = support::compare_values(a->num, b->num);
      if (f->op == Op::Lt) return c < 0;
      if (f->op == Op::Le) return c <= 0;
      if (f->op == Op::Gt) return c > 0;
      return c >= 0;
    }
    case Op::Some:
    case Op::All: {
      T b = f->arg(0);
      bool some = f->op == Op::Some;
      if (b->is_var()) {
        // some(P, btest(F, P) & G): P is bound by the btest conjunct.
        std::vector<T> conj, stack{f->arg(1)};
        while (!stack.empty()) {
          T c = stack.back();
          stack.pop_back();
          if (c->op == Op::And) {
            for (size_t i = c->arity; i-- > 0;) stack.push_back(c->arg(i));
          } else {
            conj.push_back(c);
          }
        }
        for (T c : conj)
          if (c->op == Op::BTest && c->arg(1)->is_var() && c->arg(1)->name == b->name) {
            if (!belief_) fail(c, "'btest' needs a belief state: use it in a program given to 'run' or in a closed-loop projection");
            Num p = belief_->bel(c->arg(0));
            return holds_at(ast::subst1(f->arg(1), b->name, ast::number(p)), s, start);
          }
        fail(f, "'" + show(f) + "': a variable without a domain must be bound by a conjunct btest(F, " +
                    ast::sym_name(b->name) + ")");
      }
      if (b->op != Op::Colon || !b->arg(0)->is_var()) fail(f, "expected some(X : Domain, F) in '" + show(f) + "'");
      if (f != last_quant_) {
        auto elems = d_.domain_elems(b->arg(1));
        if (elems) {
          quantifier_instances(f, *elems);
        } else {  // a domain computed in the state: instantiated each time
          T dv = value_abs(b->arg(1), s, start);
          elems = d_.domain_elems(dv);
          if (!elems) fail(b->arg(1), "unknown domain '" + show(b->arg(1)) + "'");
          for (T e : *elems) {
            bool h = holds_at(ast::subst1(f->arg(1), b->arg(0)->name, e), s, start);
            if (some && h) return true;
            if (!some && !h) return false;
          }
          return !some;
        }
      }
      // (holds_at of an instance may evaluate another quantifier: the
      // instances are a node of quant_cache_'s, which stays put, and the
      // cache is not emptied while one is being read.)
      struct Reading {
        int& depth;
        explicit Reading(int& d) : depth(d) { ++depth; }
        ~Reading() { --depth; }
      } reading{quant_depth_};
      for (T inst : *last_instances_) {
        bool h = holds_at(inst, s, start);
        if (some && h) return true;
        if (!some && !h) return false;
      }
      return !some;
    }
    case Op::BTest: {
      if (!belief_) fail(f, "'btest' needs a belief state: use it in a program given to 'run' or in a closed-loop projection");
      Num p = belief_->bel(f->arg(0));
      T v = value_abs(f->arg(1), s, start);
      if (!v->is_num()) fail(f, "btest(F, P) needs a number P, got '" + show(v) + "'");
      return support::compare_values(p, v->num) == 0;
    }
    case Op::User: case Op::Nil: case Op::Cons: case Op::Test: case Op::If: case Op::While:
    case Op::Prob: case Op::WithPol: case Op::Conc: case Op::Let: case Op::Foreach: case Op::Print:
    case Op::Solve: case Op::Solving: case Op::Ndet: case Op::PickBest: case Op::Bel: case Op::Add:
    case Op::Sub: case Op::Mul: case Op::Div: case Op::Minus: case Op::Colon: case Op::Assign:
    case Op::Start: case Op::Reg: case Op::Send: case Op::Reply: case Op::TUpdate:
    case Op::TossHead: case Op::TossTail: case Op::SetF: case Op::ClipF: case Op::AssignF:
      break;
  }
  T v = value_at(f, s, start);
  if (v->op == Op::True) return true;
  if (v->op == Op::False) return false;
  fail(f, "'" + show(f) + "' is not a boolean (its value is '" + show(v) + "')");
}

}  // namespace pg::semantics
