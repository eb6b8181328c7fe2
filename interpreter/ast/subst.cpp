#include "ast/subst.hpp"

#include <vector>

namespace pg::ast {
namespace {

// Binder positions: let(X = E, P), foreach(X : D, P), pickBest(X : D, P), some(X : D, F), all(X : D, F), some(X, F).
// Returns the bound variable or 0 (and whether the first arg holds an expression to substitute).
bool binder(T t, Sym& v) {
  if (t->kind != Kind::Compound || t->arity != 2) return false;
  if (t->op != Op::Let && t->op != Op::Foreach && t->op != Op::PickBest && t->op != Op::Some && t->op != Op::All)
    return false;
  T a = t->arg(0);
  if (a->is_var()) {
    v = a->name;
    return true;
  }
  if (a->kind == Kind::Compound && a->arity == 2 && a->arg(0)->is_var() &&
      (a->op == Op::Eq || a->op == Op::Colon)) {
    v = a->arg(0)->name;
    return true;
  }
  return false;
}

T rec(T t, std::span<const Binding> b) {
  if (t->ground) return t;
  if (t->is_var()) {
    for (size_t i = b.size(); i-- > 0;)
      if (b[i].first == t->name) return b[i].second;
    return t;
  }
  if (t->kind != Kind::Compound) return t;
  Sym v;
  if (binder(t, v)) {
    T a = t->arg(0);
    T new_a = a;
    if (!a->is_var()) {
      T rhs = rec(a->arg(1), b);  // the expression / domain is outside the scope
      T pa[2] = {a->arg(0), rhs};
      new_a = rhs == a->arg(1) ? a : fold(compound(a->name, pa));
    }
    // Drop the shadowed variable from the bindings for the body.
    std::vector<Binding> inner;
    inner.reserve(b.size());
    for (auto& x : b)
      if (x.first != v) inner.push_back(x);
    T body = inner.size() == b.size() ? rec(t->arg(1), b) : rec(t->arg(1), inner);
    if (new_a == a && body == t->arg(1)) return t;
    T args[2] = {new_a, body};
    return compound_at(t->name, args, t->occ);  // a substituted statement stays its occurrence
  }
  ArgBuf outbuf(t->arity);
  T* out = outbuf.data();
  bool changed = false;
  for (uint32_t i = 0; i < t->arity; ++i) {
    out[i] = rec(t->arg(i), b);
    changed = changed || out[i] != t->arg(i);
  }
  if (!changed) return t;
  // Fold arithmetic on numbers before interning, so no garbage term is made.
  if (t->arity == 2 && out[0]->is_num() && out[1]->is_num()) {
    const Num &a = out[0]->num, &c = out[1]->num;
    switch (t->op) {
      case Op::Add: return number(a + c);
      case Op::Sub: return number(a - c);
      case Op::Mul: return number(a * c);
      case Op::Div: if (!c.is_zero()) return number(a / c); break;
      case Op::User: case Op::Nil: case Op::Cons: case Op::Test: case Op::If: case Op::While:
      case Op::Prob: case Op::WithPol: case Op::Conc: case Op::Let: case Op::Foreach:
      case Op::Print: case Op::Solve: case Op::Solving: case Op::Ndet: case Op::PickBest:
      case Op::True: case Op::False: case Op::And: case Op::Or: case Op::Neg: case Op::Implies:
      case Op::Equiv: case Op::Eq: case Op::Neq: case Op::Lt: case Op::Le: case Op::Gt:
      case Op::Ge: case Op::Some: case Op::All: case Op::Bel: case Op::BTest: case Op::Minus:
      case Op::Colon: case Op::Assign: case Op::Start: case Op::Reg: case Op::Send: case Op::Reply:
      case Op::TUpdate: case Op::TossHead: case Op::TossTail: case Op::SetF: case Op::ClipF:
      case Op::AssignF: break;
    }
  }
  if (t->arity == 1 && t->op == Op::Minus && out[0]->is_num()) return number(-out[0]->num);
  return compound_at(t->name, std::span<const T>(out, t->arity), t->occ);
}

}  // namespace

T fold(T t) {
  if (t->kind != Kind::Compound) return t;
  switch (t->op) {
    case Op::Add:
    case Op::Sub:
    case Op::Mul:
    case Op::Div: {
      T a = t->arg(0), c = t->arg(1);
      if (!a->is_num() || !c->is_num()) return t;
      if (t->op == Op::Add) return number(a->num + c->num);
      if (t->op == Op::Sub) return number(a->num - c->num);
      if (t->op == Op::Mul) return number(a->num * c->num);
      if (c->num.is_zero()) return t;
      return number(a->num / c->num);
    }
    case Op::Minus:
      if (t->arg(0)->is_num()) return number(-t->arg(0)->num);
      return t;
    case Op::User: case Op::Nil: case Op::Cons: case Op::Test: case Op::If: case Op::While:
    case Op::Prob: case Op::WithPol: case Op::Conc: case Op::Let: case Op::Foreach: case Op::Print:
    case Op::Solve: case Op::Solving: case Op::Ndet: case Op::PickBest: case Op::True:
    case Op::False: case Op::And: case Op::Or: case Op::Neg: case Op::Implies: case Op::Equiv:
    case Op::Eq: case Op::Neq: case Op::Lt: case Op::Le: case Op::Gt: case Op::Ge: case Op::Some:
    case Op::All: case Op::Bel: case Op::BTest: case Op::Colon: case Op::Assign: case Op::Start:
    case Op::Reg: case Op::Send: case Op::Reply: case Op::TUpdate: case Op::TossHead:
    case Op::TossTail: case Op::SetF: case Op::ClipF: case Op::AssignF:
      break;
  }
  return t;
}

T subst(T t, std::span<const Binding> b) {
  if (b.empty()) return t;
  return rec(t, b);
}

}  // namespace pg::ast
