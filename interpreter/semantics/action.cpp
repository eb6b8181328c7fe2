// The Engine: primitive actions, Poss and effects (do(a, s)).
#include "semantics/engine.hpp"

#include <algorithm>
#include <cmath>

#include "ast/occurrence.hpp"
#include "semantics/engine_detail.hpp"

namespace pg::semantics {

using namespace detail;

// ---------------------------------------------------------------- actions

bool Engine::is_action(T t) const {
  if (!(t->is_atom() || t->is_compound())) return false;
  switch (t->op) {
    case Op::Send:
    case Op::Reply:
    case Op::TUpdate:
    case Op::TossHead:
    case Op::TossTail:
    case Op::SetF:
    case Op::ClipF:
    case Op::AssignF:
      return true;
    case Op::User: case Op::Nil: case Op::Cons: case Op::Test: case Op::If: case Op::While:
    case Op::Prob: case Op::WithPol: case Op::Conc: case Op::Let: case Op::Foreach: case Op::Print:
    case Op::Solve: case Op::Solving: case Op::Ndet: case Op::PickBest: case Op::True:
    case Op::False: case Op::And: case Op::Or: case Op::Neg: case Op::Implies: case Op::Equiv:
    case Op::Eq: case Op::Neq: case Op::Lt: case Op::Le: case Op::Gt: case Op::Ge: case Op::Some:
    case Op::All: case Op::Bel: case Op::BTest: case Op::Add: case Op::Sub: case Op::Mul:
    case Op::Div: case Op::Minus: case Op::Colon: case Op::Assign: case Op::Start: case Op::Reg:
      break;
  }
  return action_of(t->name, t->arity) != nullptr;
}

T Engine::ground_action(T a, State s) {
  if (a->arity == 0) return a;
  ast::ArgBuf outbuf(a->arity);
  T* out = outbuf.data();
  for (uint32_t i = 0; i < a->arity; ++i) {
    T x = a->arg(i);
    if ((a->op == Op::SetF || a->op == Op::ClipF || a->op == Op::AssignF) && i == 0) {
      if (!(x->is_atom() || x->is_compound()) || !d_.fluent(x->name, x->arity))
        fail(x, "'" + show(a) + "': '" + show(x) + "' is not a fluent");
      out[i] = fluent_key(x, s, nullptr);
    } else {
      out[i] = value_abs(x, s, nullptr);
    }
  }
  return ast::compound(a->name, std::span<const T>(out, a->arity));
}

bool Engine::poss(T g, State s) {
  if (g->op == Op::TUpdate) return true;  // moving time back is an error in apply(), not a block
  auto it = d_.poss.find(domain::sig(g->name, g->arity));
  if (it == d_.poss.end() || it->second.empty()) return true;
  for (auto& p : it->second) {
    std::vector<ast::Binding> b;
    bool match = true;
    for (uint32_t i = 0; i < g->arity; ++i) {
      T h = p.head->arg(i);
      if (h->is_var()) {
        b.push_back({h->name, g->arg(i)});
      } else if (!values_equal(h, g->arg(i))) {
        match = false;
      }
    }
    if (match && holds(ast::subst(p.cond, b), s)) return true;
  }
  return false;
}

void Engine::effects(T eff, State s, std::vector<std::pair<T, T>>& upd) {
  if (eff->op == Op::Nil) return;
  if (eff->op == Op::Cons) {  // each element in turn (an improper tail is ignored, as list_elems does)
    for (T t = eff; t->op == Op::Cons; t = t->arg(1)) effects(t->arg(0), s, upd);
    return;
  }
  if (eff->op == Op::Assign) {
    T f = eff->arg(0);
    if (!(f->is_atom() || f->is_compound()) || !d_.fluent(f->name, f->arity))
      fail(eff, "left side of ':=' is not a fluent in '" + show(eff) + "'");
    upd.push_back({fluent_key(f, s, nullptr), value_abs(eff->arg(1), s, nullptr)});
    return;
  }
  if (eff->op == Op::If) {
    if (holds(eff->arg(0), s)) {
      effects(eff->arg(1), s, upd);
    } else if (eff->arity == 3) {
      effects(eff->arg(2), s, upd);
    }
    return;
  }
  if (eff->op == Op::Foreach) {
    T b = eff->arg(0);
    auto elems = d_.domain_elems(b->arg(1));
    if (!elems) fail(b, "unknown domain '" + show(b->arg(1)) + "'");
    for (T e : *elems) effects(ast::subst1(eff->arg(1), b->arg(0)->name, e), s, upd);
    return;
  }
  fail(eff, "not an effect: '" + show(eff) + "' (expected F := V, if(C, Effects) or a list of effects)");
}

State Engine::apply(T g, State s) {
  switch (g->op) {
    case Op::Send:
    case Op::Reply:
      return with_updates(d_, s, {{ast::compound(names().reg, {g->arg(0)}), g->arg(1)}});
    case Op::TUpdate:
      // The clock moves during a step: relative programs cannot follow.
      if (rel_) throw RelativeFallback{};
      if (!g->arg(0)->is_num()) fail(g, "tUpdate needs a number");
      if (g->arg(0)->num < s->start)
        fail(g, "tUpdate(" + g->arg(0)->num.to_string() + ") would move time back from " + s->start.to_string());
      return with_start(s, g->arg(0)->num);
    case Op::TossHead:
    case Op::TossTail:
      return s;
    case Op::SetF:
      return with_updates(d_, s, {{g->arg(0), names().t_true}});
    case Op::ClipF:
      return with_updates(d_, s, {{g->arg(0), names().t_false}});
    case Op::AssignF:
      return with_updates(d_, s, {{g->arg(0), g->arg(1)}});
    case Op::User: case Op::Nil: case Op::Cons: case Op::Test: case Op::If: case Op::While:
    case Op::Prob: case Op::WithPol: case Op::Conc: case Op::Let: case Op::Foreach: case Op::Print:
    case Op::Solve: case Op::Solving: case Op::Ndet: case Op::PickBest: case Op::True:
    case Op::False: case Op::And: case Op::Or: case Op::Neg: case Op::Implies: case Op::Equiv:
    case Op::Eq: case Op::Neq: case Op::Lt: case Op::Le: case Op::Gt: case Op::Ge: case Op::Some:
    case Op::All: case Op::Bel: case Op::BTest: case Op::Add: case Op::Sub: case Op::Mul:
    case Op::Div: case Op::Minus: case Op::Colon: case Op::Assign: case Op::Start: case Op::Reg:
      break;
  }
  const domain::ActionDecl* ad = action_of(g->name, g->arity);
  if (!ad) fail(g, "undefined action '" + domain::sig_text(g->name, g->arity) + "'");
  std::vector<ast::Binding> b;
  for (uint32_t i = 0; i < g->arity; ++i)
    if (ad->head->arg(i)->is_var()) b.push_back({ad->head->arg(i)->name, g->arg(i)});
  std::vector<std::pair<T, T>>& upd = upd_;  // (effects never applies an action: not re-entered)
  upd.clear();
  effects(ast::subst(ad->effects, b), s, upd);
  return with_updates(d_, s, upd);
}

}  // namespace pg::semantics
