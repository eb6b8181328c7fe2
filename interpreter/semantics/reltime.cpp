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
  // Every interval stays within the times relative mode covers (|now| below
  // 10^12, PlainStepper::relative_time), with room for twice that.
  static const Num kSpan(int64_t{1} << 41);
  valid_.lo = -kSpan;
  valid_.hi = kSpan;
  if (!now.exact()) valid_.point = true;
}

void Engine::cap_validity() {
  const Num mag = Num(2) * (valid_now_.sign() < 0 ? -valid_now_ : valid_now_) + Num(2);
  Validity cap;
  cap.lo = -mag;
  cap.hi = mag;
  valid_.intersect(cap);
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
    // than four times the comparison's tolerance, t * max(1, |x|, |y|) with
    // x = a.c now + a.k, y = b.c now + b.k; that maximum is at most
    // 1 + K + C |now| (C, K the larger coefficients).
    if (r == 0) {
      if (!(dc.is_zero() && dk.is_zero())) depends_on_now();
      return r;
    }
    const double t4 = 4 * support::kCompareTolerance;
    const double C = std::max(std::fabs(a.c.to_double()), std::fabs(b.c.to_double()));
    const double K = std::max(std::fabs(a.k.to_double()), std::fabs(b.k.to_double()));
    // A bound as an exact multiple of 2^-20 on the safe side (the cache
    // compares exact numbers); false where it is out of range.
    auto safe = [](double v, bool down, Num& out) {
      const double scaled = std::ldexp(v, 20);
      if (!(std::fabs(scaled) < 0x1p62)) return false;
      out = Num::ratio(static_cast<int64_t>(down ? std::floor(scaled) : std::ceil(scaled)), int64_t{1} << 20);
      return true;
    };
    const double adc = std::fabs(dc.to_double());
    if (dc.is_zero()) {
      // The difference is dk at every time; the tolerance grows with |now|:
      // |dk| > t4 (1 + K + C |now|) while |now| < (|dk| / t4 - 1 - K) / C
      // (C > 0: a relative value is in it).
      // (A whole number where it can be, so that the interval's ends
      // compare on the integer path.)
      double bound = (std::fabs(dk.to_double()) / t4 - 1 - K) / C;
      if (bound >= 2) bound = std::floor(bound);
      Num hi, lo;
      if (!(bound > 0) || !safe(bound, true, hi) || !safe(-bound, false, lo)) {
        depends_on_now();
        return r;
      }
      narrow(hi, true);
      narrow(lo, false);
      return r;
    }
    const double root = -dk.to_double() / dc.to_double();
    const bool below = (r < 0) == (dc.sign() > 0);
    Num bound;
    if (adc > 2 * t4 * C) {
      // At distance d from the root on the answer's side the difference is
      // |dc| d, the tolerance at most t4 (1 + K + C (|root| + d)): the
      // answer holds for every d > w, on that whole side.
      const double w = t4 * (1 + K + C * std::fabs(root)) / (adc - t4 * C);
      if (safe(below ? root - w : root + w, below, bound)) {
        narrow(bound, below);
        return r;
      }
      depends_on_now();
      return r;
    }
    // Coefficients of now that differ by less than the tolerance itself: the
    // answer is kept within twice the magnitude of now, with the tolerance
    // at the interval's largest time.
    cap_validity();
    const double mag = std::max(std::fabs(valid_.lo.to_double()), std::fabs(valid_.hi.to_double()));
    const double A = std::fabs(a.c.to_double()) * mag + std::fabs(a.k.to_double());
    const double B = std::fabs(b.c.to_double()) * mag + std::fabs(b.k.to_double());
    const double w = t4 * std::max({1.0, A, B}) / adc;
    if (!safe(below ? root - w : root + w, below, bound)) {
      depends_on_now();
      return r;
    }
    narrow(bound, below);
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
