// Helpers shared by the files of the Engine (engine.cpp: locations and
// expansion; eval.cpp: values and formulas; wake.cpp: wake times;
// action.cpp: actions and effects; transition.cpp: Final and turn;
// initial_state.cpp: initial states). Not part of the interface.
#pragma once
#include "ast/printer.hpp"
#include "semantics/engine.hpp"

namespace pg::semantics::detail {

using ast::Kind;
using ast::names;
using ast::Names;
using ast::show;

inline constexpr int kMaxRecursion = 20000;

inline T bool_atom(bool b) { return b ? names().t_true : names().t_false; }

// [H | R], written H when R is nil: [H] and H have the same turns and Final
// (up to one silent step), and without this a while loop at the end of a
// sequence would nest one level deeper on every iteration ([[[P, W]]]).
//
// A head that is itself a sequence [X | Y] is spliced in: [X | seq(Y, R)]
// (sequencing is associative). Otherwise a recursion such as
// proc(p(N), [a, p(N-1), b]) nests sequences N deep to the left, and turn and
// Final walk that whole nesting at every step: time cubic in N. Splicing
// costs the head's spine once; the result's head is then never a sequence.
inline T seq(T h, T rest) {
  if (rest->op == Op::Nil) return h;
  if (h->op == Op::Cons) {
    T a[2] = {h->arg(0), h->arg(1)->op == Op::Nil ? rest : seq(h->arg(1), rest)};
    return ast::compound(names().cons, a);
  }
  T a[2] = {h, rest};
  return ast::compound(names().cons, a);
}

// Written as arithmetic (a number, start, or an operator): its value is a
// number or an error, never an atom (so = can compare without interning).
inline bool numeric_expr(T t) {
  switch (t->op) {
    case Op::Start: case Op::Add: case Op::Sub: case Op::Mul: case Op::Div: case Op::Minus:
      return true;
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
  return t->kind == Kind::Number;
}

inline bool values_equal(T a, T b) {
  if (a == b) return true;
  if (a->is_num() && b->is_num()) return support::compare_values(a->num, b->num) == 0;
  return false;
}

}  // namespace pg::semantics::detail
