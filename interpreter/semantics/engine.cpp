#include "semantics/engine.hpp"

#include <algorithm>
#include <cmath>

#include "ast/occurrence.hpp"
#include "ast/printer.hpp"

namespace pg::semantics {

using ast::Kind;
using ast::names;
using ast::Names;
using ast::show;

namespace {
constexpr int kMaxRecursion = 20000;

T bool_atom(bool b) { return b ? names().t_true : names().t_false; }

// [H | R], written H when R is nil: [H] and H have the same turns and Final
// (up to one silent step), and without this a while loop at the end of a
// sequence would nest one level deeper on every iteration ([[[P, W]]]).
//
// A head that is itself a sequence [X | Y] is spliced in: [X | seq(Y, R)]
// (sequencing is associative). Otherwise a recursion such as
// proc(p(N), [a, p(N-1), b]) nests sequences N deep to the left, and turn and
// Final walk that whole nesting at every step: time cubic in N. Splicing
// costs the head's spine once; the result's head is then never a sequence.
T seq(T h, T rest) {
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
bool numeric_expr(T t) {
  switch (t->op) {
    case Op::Start: case Op::Add: case Op::Sub: case Op::Mul: case Op::Div: case Op::Minus:
      return true;
    default:
      return t->kind == Kind::Number;
  }
}

bool values_equal(T a, T b) {
  if (a == b) return true;
  if (a->is_num() && b->is_num()) return support::compare_values(a->num, b->num) == 0;
  return false;
}
}  // namespace

// Where a too-deep recursion is reported: a call built at run time (p(N-1)
// with N bound) has no location of its own, so the procedure it calls
// names the place (STYLE.md rule 11).
support::Loc Engine::recursion_loc(T p) const {
  support::Loc l = ast::loc_of(p);
  if (l.known()) return l;
  if (p->is_atom() || p->is_compound())
    if (const domain::ProcDecl* pd = d_.proc(p->name, p->arity)) return pd->loc;
  return l;
}

namespace {
bool in_prelude(const support::Loc& l) {
  return l.known() && support::sources().get(l.file).name.rfind("<stdlib>/", 0) == 0;
}
}  // namespace

support::Loc Engine::locate(T at) const {
  const uint32_t occ = ctx_ ? ctx_->occ : 0;
  if (at && occ) {
    support::Loc l = ast::subterm_loc(occ, at);
    if (l.known()) return l;
  }
  if (at && at->occ) return ast::occurrence_loc(at->occ);
  support::Loc l = at ? ast::loc_of(at) : support::Loc{};
  if (occ && (!l.known() || in_prelude(l))) return ast::occurrence_loc(occ);  // built at run time
  return l;
}

void Engine::fail(T at, const std::string& msg) const { throw RuntimeError{locate(at), msg}; }

// ---------------------------------------------------------------- values

T Engine::fluent_key(T t, State s, const Num* start) {
  if (t->is_atom()) return t;
  ast::ArgBuf outbuf(t->arity);
  T* out = outbuf.data();
  bool changed = false;
  for (uint32_t i = 0; i < t->arity; ++i) {
    out[i] = value_at(t->arg(i), s, start);
    changed = changed || out[i] != t->arg(i);
  }
  return changed ? ast::compound(t->name, std::span<const T>(out, t->arity)) : t;
}

// A term with an occurrence of its own (a query or watch read from the
// command line or the REPL) is the context of its own mistakes.
T Engine::value(T t, State s) {
  Context here(*this, t);
  return value_at(t, s, nullptr);
}
bool Engine::holds(T f, State s) {
  Context here(*this, f);
  return holds_at(f, s, nullptr);
}

Num Engine::number_value(T t, State s) {
  Context here(*this, t);
  T v = value_at(t, s, nullptr);
  if (!v->is_num()) fail(t, "expected a number, but '" + show(t) + "' is '" + show(v) + "'");
  return v->num;
}

bool Engine::eval_num(T t, State s, const Num* start, Num& out) {
  if (t->kind == Kind::Number) {
    out = t->num;
    return true;
  }
  switch (t->op) {
    case Op::Start:
      out = start ? *start : s->start;
      return true;
    case Op::Add:
    case Op::Sub:
    case Op::Mul:
    case Op::Div: {
      Num a, b;
      if (!eval_num(t->arg(0), s, start, a) || !eval_num(t->arg(1), s, start, b)) return false;
      if (t->op == Op::Add) out = a + b;
      else if (t->op == Op::Sub) out = a - b;
      else if (t->op == Op::Mul) out = a * b;
      else if (b.is_zero()) return false;
      else out = a / b;
      return true;
    }
    case Op::Minus: {
      Num a;
      if (!eval_num(t->arg(0), s, start, a)) return false;
      out = -a;
      return true;
    }
    default: {
      if (t->kind != Kind::Atom && t->kind != Kind::Compound) return false;
      T v = value_at(t, s, start);
      if (!v->is_num()) return false;
      out = v->num;
      return true;
    }
  }
}

T Engine::value_at(T t, State s, const Num* start) {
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
  switch (t->op) {
    case Op::Start:
      return ast::number(start ? *start : s->start);
    case Op::Nil:
    case Op::True:
    case Op::False:
      return t;
    case Op::Add:
    case Op::Sub:
    case Op::Mul:
    case Op::Div: {
      Num r;
      if (eval_num(t, s, start, r)) {
        if (r.is_nan()) fail(t, "arithmetic in '" + show(t) + "' has no defined value (NaN, e.g. inf - inf)");
        return ast::number(r);
      }
      T a = value_at(t->arg(0), s, start), b = value_at(t->arg(1), s, start);
      if (!a->is_num() || !b->is_num())
        fail(t, "arithmetic on a non-number in '" + show(t) + "' ('" + show(a) + "', '" + show(b) + "')");
      if (t->op == Op::Add) return ast::number(a->num + b->num);
      if (t->op == Op::Sub) return ast::number(a->num - b->num);
      if (t->op == Op::Mul) return ast::number(a->num * b->num);
      if (b->num.is_zero()) fail(t, "division by zero in '" + show(t) + "'");
      return ast::number(a->num / b->num);
    }
    case Op::Minus: {
      Num r;
      if (eval_num(t, s, start, r)) return ast::number(r);
      T a = value_at(t->arg(0), s, start);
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
      for (auto& e : el) e = value_at(e, s, start);
      return ast::list(el);
    }
    default:
      if (ast::is_formula_op(t->op)) return bool_atom(holds_at(t, s, start));
      break;
  }
  if (d_.fluent(t->name, t->arity)) return value_of(d_, s, fluent_key(t, s, start));
  if (t->is_atom()) return t;
  return fluent_key(t, s, start);  // a constructor term: arguments evaluated
}

bool Engine::holds_at(T f, State s, const Num* start) {
  switch (f->kind) {
    case Kind::Var:
      fail(f, "unbound variable '" + ast::sym_name(f->name) + "'");
    case Kind::Number:
    case Kind::String:
      fail(f, "'" + show(f) + "' is not a formula");
    default:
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
      Num x, y;
      bool eq = numeric_expr(f->arg(0)) && numeric_expr(f->arg(1)) && eval_num(f->arg(0), s, start, x) &&
                        eval_num(f->arg(1), s, start, y)
                    ? support::compare_values(x, y) == 0
                    : values_equal(value_at(f->arg(0), s, start), value_at(f->arg(1), s, start));
      return f->op == Op::Eq ? eq : !eq;
    }
    case Op::Lt:
    case Op::Le:
    case Op::Gt:
    case Op::Ge: {
      Num x, y;
      if (eval_num(f->arg(0), s, start, x) && eval_num(f->arg(1), s, start, y)) {
        if (x.is_nan() || y.is_nan())
          fail(f, "cannot compare an undefined number (NaN) in '" + show(f) + "'");
        int c = support::compare_values(x, y);
        if (f->op == Op::Lt) return c < 0;
        if (f->op == Op::Le) return c <= 0;
        if (f->op == Op::Gt) return c > 0;
        return c >= 0;
      }
      T a = value_at(f->arg(0), s, start), b = value_at(f->arg(1), s, start);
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
      auto elems = d_.domain_elems(b->arg(1));
      if (!elems) {
        T dv = value_at(b->arg(1), s, start);
        elems = d_.domain_elems(dv);
        if (!elems) fail(b->arg(1), "unknown domain '" + show(b->arg(1)) + "'");
      }
      for (T e : *elems) {
        bool h = holds_at(ast::subst1(f->arg(1), b->arg(0)->name, e), s, start);
        if (some && h) return true;
        if (!some && !h) return false;
      }
      return !some;
    }
    case Op::BTest: {
      if (!belief_) fail(f, "'btest' needs a belief state: use it in a program given to 'run' or in a closed-loop projection");
      Num p = belief_->bel(f->arg(0));
      T v = value_at(f->arg(1), s, start);
      if (!v->is_num()) fail(f, "btest(F, P) needs a number P, got '" + show(v) + "'");
      return support::compare_values(p, v->num) == 0;
    }
    default:
      break;
  }
  T v = value_at(f, s, start);
  if (v->op == Op::True) return true;
  if (v->op == Op::False) return false;
  fail(f, "'" + show(f) + "' is not a boolean (its value is '" + show(v) + "')");
}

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
    default: {
      T v = value_at(e, s, nullptr);
      if (!v->is_num()) return false;
      a = Num(0);
      b = v->num;
      return true;
    }
  }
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
    default:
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
    default:
      return action_of(t->name, t->arity) != nullptr;
  }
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
      out[i] = value_at(x, s, nullptr);
    }
  }
  return ast::compound(a->name, std::span<const T>(out, a->arity));
}

bool Engine::poss(T g, State s) {
  switch (g->op) {
    case Op::TUpdate:  // moving time back is an error in apply(), not a block
      return true;
    case Op::Send:
    case Op::Reply:
    case Op::TossHead:
    case Op::TossTail:
    case Op::SetF:
    case Op::ClipF:
    case Op::AssignF:
      break;
    default:
      break;
  }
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
  if (eff->op == Op::Cons) {
    std::vector<T> el;
    ast::list_elems(eff, el);
    for (T e : el) effects(e, s, upd);
    return;
  }
  if (eff->op == Op::Assign) {
    T f = eff->arg(0);
    if (!(f->is_atom() || f->is_compound()) || !d_.fluent(f->name, f->arity))
      fail(eff, "left side of ':=' is not a fluent in '" + show(eff) + "'");
    upd.push_back({fluent_key(f, s, nullptr), value_at(eff->arg(1), s, nullptr)});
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
    default:
      break;
  }
  const domain::ActionDecl* ad = action_of(g->name, g->arity);
  if (!ad) fail(g, "undefined action '" + domain::sig_text(g->name, g->arity) + "'");
  std::vector<ast::Binding> b;
  for (uint32_t i = 0; i < g->arity; ++i)
    if (ad->head->arg(i)->is_var()) b.push_back({ad->head->arg(i)->name, g->arg(i)});
  std::vector<std::pair<T, T>> upd;
  effects(ast::subst(ad->effects, b), s, upd);
  return with_updates(d_, s, upd);
}

// ---------------------------------------------------------------- programs

T Engine::expand_call(T call) {
  auto it = call_cache_.find(call);
  if (it != call_cache_.end()) return it->second;
  const domain::ProcDecl* p = d_.proc(call->name, call->arity);
  if (!p) fail(call, "undefined procedure or action '" + domain::sig_text(call->name, call->arity) + "'");
  std::vector<ast::Binding> b;
  for (uint32_t i = 0; i < call->arity; ++i) b.push_back({p->params[i], call->arg(i)});
  if (p->from_stdlib && call->is_compound()) {
    // A prelude procedure (waitTime): its statements are located at the
    // user's call, so a mistake in its arguments points there.
    support::Loc site = locate(call);
    if (site.known() && !in_prelude(site)) {
      auto key = std::make_pair(call, ctx_);
      auto pit = prelude_cache_.find(key);
      if (pit != prelude_cache_.end()) return pit->second;
      T body = ast::relocate(ast::subst(p->body, b), ast::new_occurrence(site));
      prelude_cache_.emplace(key, body);
      return body;
    }
  }
  T body = ast::subst(p->body, b);
  call_cache_.emplace(call, body);
  return body;
}

void Engine::prune_dead() {
  auto dead = [](const auto& kv) { return ast::gc::dead(kv.first) || ast::gc::dead(kv.second); };
  std::erase_if(call_cache_, dead);
  std::erase_if(foreach_cache_, dead);
  std::erase_if(prelude_cache_, [](const auto& kv) {
    return ast::gc::dead(kv.first.first) || (kv.first.second && ast::gc::dead(kv.first.second)) ||
           ast::gc::dead(kv.second);
  });
}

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
      T v = value(b->arg(1), s);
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
    default:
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
      prints_of(ast::subst1(p->arg(1), b->arg(0)->name, value(b->arg(1), s)), s, out);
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
    default:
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
        r.wake = wake(p->arg(0), s);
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
      T v = value(b->arg(1), s);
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
        r.wake = std::min(*wake_a, *r.wake, [](const Num& x, const Num& y) { return x < y; });
      } else if (wake_a) {
        r.wake = wake_a;
      }
      return;
    }
    default:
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

// ---------------------------------------------------------------- initial states

std::vector<std::pair<Num, State>> Engine::initial_states(std::optional<uint64_t> max) {
  std::vector<std::pair<Num, std::vector<std::pair<T, T>>>> acc{{Num(1), {}}};
  for (auto& in : d_.inits) {
    Num total(0);
    for (auto& [w, v] : in.dist) total = total + w;
    std::vector<std::pair<Num, std::vector<std::pair<T, T>>>> next;
    State s0 = make_state(d_, Num(0), {});
    T key = fluent_key(in.fluent, s0, nullptr);
    for (auto& [w, kv] : acc)
      for (auto& [wv, v] : in.dist) {
        if (wv.is_zero()) continue;
        auto kv2 = kv;
        kv2.push_back({key, value_at(v, s0, nullptr)});
        next.push_back({w * (wv / total), std::move(kv2)});
        if (max && next.size() > *max)  // counted while enumerating, before memory runs out
          throw RuntimeError{in.loc, "more than " + std::to_string(*max) +
                                         " initial situations (the combinations of the initially priors, up to "
                                         "this one; the limit is --max-configs)"};
      }
    acc = std::move(next);
  }
  // Merge equal states (e.g. two clauses for one fluent), keep first-seen order.
  std::vector<std::pair<Num, State>> out;
  std::unordered_map<State, size_t> index;
  for (auto& [w, kv] : acc) {
    State s = make_state(d_, Num(0), kv);
    auto [it, fresh] = index.emplace(s, out.size());
    if (fresh)
      out.push_back({w, s});
    else
      out[it->second].first = out[it->second].first + w;
  }
  return out;
}

}  // namespace pg::semantics

namespace pg::semantics {

State Engine::sample_initial_state(const std::function<double()>& u01) {
  State s0 = make_state(d_, Num(0), {});
  std::vector<std::pair<T, T>> kv;
  for (auto& in : d_.inits) {
    double total = 0;
    for (auto& [w, v] : in.dist) total += w.to_double();
    double r = u01() * total;
    T pick = in.dist.back().second;
    for (auto& [w, v] : in.dist) {
      if (w.is_zero()) continue;
      if (r < w.to_double()) {
        pick = v;
        break;
      }
      r -= w.to_double();
    }
    kv.push_back({fluent_key(in.fluent, s0, nullptr), value_at(pick, s0, nullptr)});
  }
  return make_state(d_, Num(0), kv);
}

}  // namespace pg::semantics
