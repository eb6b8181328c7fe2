// The Engine: relative time (docs/architecture.md, "Relative time"). Numbers
// linear in the configuration's time, their comparisons and the validity of
// what is computed from them; shifting a relative program by a jump and
// making it absolute again.
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "semantics/engine.hpp"
#include "semantics/engine_detail.hpp"

namespace pg::semantics {

using namespace detail;

bool Validity::contains(const Num& now) const {
  if (point) return false;
  int l = now.compare(lo), h = now.compare(hi);
  if (l < 0 || (l == 0 && lo_strict)) return false;
  if (h > 0 || (h == 0 && hi_strict)) return false;
  return true;
}

void Validity::intersect(const Validity& o) {
  point = point || o.point;
  int l = o.lo.compare(lo), h = o.hi.compare(hi);
  if (l > 0 || (l == 0 && o.lo_strict)) lo = o.lo, lo_strict = o.lo_strict || (l == 0 && lo_strict);
  if (h < 0 || (h == 0 && o.hi_strict)) hi = o.hi, hi_strict = o.hi_strict || (h == 0 && hi_strict);
}

void Engine::begin_validity(const Num& now) {
  valid_now_ = now;
  valid_ = Validity{};
  // Every resolution is kept to times of at most twice this magnitude: the
  // tolerance of double-mode comparisons grows with the numbers compared.
  Num mag = Num(2) * (now.sign() < 0 ? -now : now) + Num(2);
  valid_.lo = -mag;
  valid_.hi = mag;
  if (!now.exact()) valid_.point = true;
}

T Engine::now_term(const Num& k) {
  T a[1] = {ast::number(k)};
  return ast::compound(now_sym_, a);
}

TNum Engine::now_of(State s, const TNum* start) const {
  if (start) return *start;
  if (rel_) return TNum{Num(1), Num(0)};
  return TNum{Num(0), s->start};
}

Num Engine::abs_of(const TNum& x, State s) const {
  if (x.c.is_zero()) return x.k;
  if (x.c == Num(1)) return s->start + x.k;
  return x.c * s->start + x.k;
}

TNum Engine::t_add(const TNum& a, const TNum& b, State s, bool sub) {
  if (a.c.is_zero() && b.c.is_zero()) return TNum{Num(0), sub ? a.k - b.k : a.k + b.k};
  TNum r{sub ? a.c - b.c : a.c + b.c, sub ? a.k - b.k : a.k + b.k};
  if (r.c.exact() && r.k.exact()) return r;
  depends_on_now();
  Num x = abs_of(a, s), y = abs_of(b, s);
  return TNum{Num(0), sub ? x - y : x + y};
}

TNum Engine::t_mul(const TNum& a, const TNum& b, State s) {
  if (a.c.is_zero() && b.c.is_zero()) return TNum{Num(0), a.k * b.k};
  TNum r;
  if (a.c.is_zero()) {
    r = TNum{a.k * b.c, a.k * b.k};
  } else if (b.c.is_zero()) {
    r = TNum{a.c * b.k, a.k * b.k};
  } else {
    depends_on_now();
    return TNum{Num(0), abs_of(a, s) * abs_of(b, s)};
  }
  if (r.c.exact() && r.k.exact()) return r;
  depends_on_now();
  return TNum{Num(0), abs_of(a, s) * abs_of(b, s)};
}

bool Engine::t_div(const TNum& a, const TNum& b, State s, TNum& out) {
  Num d = b.k;
  if (!b.c.is_zero()) {
    depends_on_now();
    d = abs_of(b, s);
  }
  if (d.is_zero()) return false;
  if (a.c.is_zero()) {
    out = TNum{Num(0), a.k / d};
    return true;
  }
  out = TNum{a.c / d, a.k / d};
  if (out.c.exact() && out.k.exact()) return true;
  depends_on_now();
  out = TNum{Num(0), abs_of(a, s) / d};
  return true;
}

TNum Engine::t_neg(const TNum& a) {
  if (a.c.is_zero()) return TNum{Num(0), -a.k};
  return TNum{-a.c, -a.k};
}

T Engine::term_of(const TNum& x, State s) {
  if (x.c.is_zero()) return ast::number(x.k);
  if (rel_ && x.c == Num(1)) return now_term(x.k);
  depends_on_now();
  return ast::number(abs_of(x, s));
}

int Engine::t_cmp(const TNum& a, const TNum& b, State s, bool tolerant) {
  const Num x = abs_of(a, s), y = abs_of(b, s);
  const int r = tolerant ? support::compare_values(x, y) : x.compare(y);
  if (!rel_ || valid_.point) return r;
  if (a.c.is_zero() && b.c.is_zero()) return r;  // no relative time in it
  const Num dc = a.c - b.c, dk = a.k - b.k;
  if (!dc.exact() || !dk.exact()) {
    depends_on_now();
    return r;
  }
  auto narrow = [&](const Num& bound, bool below) {
    // now < bound (below) or now > bound, strictly.
    if (below) {
      int c = bound.compare(valid_.hi);
      if (c < 0 || (c == 0 && !valid_.hi_strict)) valid_.hi = bound, valid_.hi_strict = true;
    } else {
      int c = bound.compare(valid_.lo);
      if (c > 0 || (c == 0 && !valid_.lo_strict)) valid_.lo = bound, valid_.lo_strict = true;
    }
    if (!valid_.contains(valid_now_)) depends_on_now();
  };
  if (tolerant && !support::exact_arithmetic()) {
    // Double mode: the answer is the same wherever the two differ by more
    // than (four times) the comparison's tolerance.
    if (r == 0) {
      if (!(dc.is_zero() && dk.is_zero())) depends_on_now();
      return r;
    }
    const double mag = std::max(std::fabs(valid_.lo.to_double()), std::fabs(valid_.hi.to_double()));
    const double A = std::fabs(a.c.to_double()) * mag + std::fabs(a.k.to_double());
    const double B = std::fabs(b.c.to_double()) * mag + std::fabs(b.k.to_double());
    const double m = 4 * support::kCompareTolerance * std::max({1.0, A, B});
    if (dc.is_zero()) {
      if (!(std::fabs(dk.to_double()) > m)) depends_on_now();
      return r;
    }
    const double root = -dk.to_double() / dc.to_double(), w = m / std::fabs(dc.to_double());
    const bool below = (r < 0) == (dc.sign() > 0);
    // The bound as an exact multiple of 2^-20 on the safe side, so that the
    // cache compares exact numbers.
    const double scaled = std::ldexp(below ? root - w : root + w, 20);
    if (!(std::fabs(scaled) < 0x1p62)) {
      depends_on_now();
      return r;
    }
    narrow(Num::ratio(static_cast<int64_t>(below ? std::floor(scaled) : std::ceil(scaled)), int64_t{1} << 20), below);
    return r;
  }
  if (dc.is_zero()) return r;  // exact: the sign of dk whatever now is
  if (r == 0) {
    depends_on_now();
    return r;
  }
  Num root = -dk / dc;
  if (!root.exact()) {
    depends_on_now();
    return r;
  }
  narrow(root, (r < 0) == (dc.sign() > 0));
  return r;
}

namespace {

// t with leaf(x) for each subterm x for which it is not null. Programs are
// trees read from the source (their shared subterms are few and small), so
// no memo.
template <class Leaf>
T rebuild(T t, Leaf&& leaf, bool fold) {
  if (t->kind != ast::Kind::Compound) return t;
  if (T l = leaf(t)) return l;
  ast::ArgBuf outbuf(t->arity);
  T* out = outbuf.data();
  bool changed = false;
  for (uint32_t i = 0; i < t->arity; ++i) {
    out[i] = rebuild(t->arg(i), leaf, fold);
    changed = changed || out[i] != t->arg(i);
  }
  T r = t;
  if (changed) {
    r = nullptr;
    if (fold && t->arity == 2 && out[0]->is_num() && out[1]->is_num()) {
      const Num &a = out[0]->num, &c = out[1]->num;
      if (t->op == Op::Add) r = ast::number(a + c);
      else if (t->op == Op::Sub) r = ast::number(a - c);
      else if (t->op == Op::Mul) r = ast::number(a * c);
      else if (t->op == Op::Div && !c.is_zero()) r = ast::number(a / c);
    }
    if (!r && fold && t->arity == 1 && t->op == Op::Minus && out[0]->is_num()) r = ast::number(-out[0]->num);
    if (!r) r = ast::compound_at(t->name, std::span<const T>(out, t->arity), t->occ);
  }
  return r;
}

}  // namespace

T Engine::shift(T prog, const Num& delta) {
  if (delta.is_zero()) return prog;
  ShiftKey key{prog, delta};
  auto it = shift_cache_.find(key);
  if (it != shift_cache_.end()) return it->second;
  T r = rebuild(prog, [&](T t) -> T { return is_now(t) ? now_term(t->arg(0)->num - delta) : nullptr; }, false);
  shift_cache_.emplace(key, r);
  return r;
}

T Engine::absolute(T prog, const Num& now) {
  return rebuild(prog, [&](T t) -> T { return is_now(t) ? ast::number(now + t->arg(0)->num) : nullptr; }, true);
}

}  // namespace pg::semantics
