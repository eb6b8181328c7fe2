#include "support/weight.hpp"

#include <cmath>
#include <functional>
#include <numeric>
#include <optional>
#include <ostream>
#include <stdexcept>

namespace pg::support {

using boost::multiprecision::lsb;
using boost::multiprecision::msb;

// The unbounded forms. Dyadic: m * 2^e with m odd. Big: anything else that
// does not fit the small form.
struct Rational::Heap {
  bool dyadic = false;
  int64_t e = 0;
  BigInt m;
  std::optional<BigRational> q;  // big only (a dyadic copies no rational)
};

namespace {

constexpr int64_t kMax = INT64_MAX;

int ctz128(UInt128 x) {
  auto lo = static_cast<uint64_t>(x);
  if (lo) return __builtin_ctzll(lo);
  return 64 + __builtin_ctzll(static_cast<uint64_t>(x >> 64));
}

UInt128 gcd128(UInt128 a, UInt128 b) {
  if ((a >> 64) == 0 && (b >> 64) == 0) return std::gcd(static_cast<uint64_t>(a), static_cast<uint64_t>(b));
  if (a == 0) return b;
  if (b == 0) return a;
  int shift = ctz128(a | b);
  a >>= ctz128(a);
  do {
    b >>= ctz128(b);
    if (a > b) std::swap(a, b);
    b -= a;
  } while (b != 0);
  return a << shift;
}

BigInt big_of(Int128 v) {
  bool neg = v < 0;
  UInt128 u = neg ? UInt128(0) - static_cast<UInt128>(v) : static_cast<UInt128>(v);
  BigInt r = BigInt(static_cast<uint64_t>(u >> 64));
  r <<= 64;
  r += static_cast<uint64_t>(u);
  return neg ? BigInt(-r) : r;
}

bool fits(const BigInt& v) { return v <= kMax && v >= -kMax; }

// Strips the factors 2 of m (m != 0) into e.
void make_odd(BigInt& m, int64_t& e) {
  unsigned tz = m.sign() > 0 ? lsb(m) : lsb(BigInt(-m));
  if (tz) {
    m >>= tz;
    e += tz;
  }
}

}  // namespace

void Rational::drop() noexcept {
  if (!small()) delete heap();
  n_ = 0;
  d_ = 1;
}

void Rational::set_heap(Heap* h) {
  drop();
  n_ = reinterpret_cast<int64_t>(h);
  d_ = 0;
}

void Rational::copy_from(const Rational& o) {
  if (o.small()) {
    n_ = o.n_;
    d_ = o.d_;
  } else {
    n_ = reinterpret_cast<int64_t>(new Heap(*o.heap()));
    d_ = 0;
  }
}

Rational::Form Rational::form() const {
  if (small()) return Form::Small;
  return heap()->dyadic ? Form::Dyadic : Form::Big;
}

int Rational::sign() const {
  if (small()) return (n_ > 0) - (n_ < 0);
  return heap()->dyadic ? heap()->m.sign() : heap()->q->sign();
}

void Rational::set_ratio(Int128 n, Int128 d) {
  if (d == 0) throw std::overflow_error("division by zero");
  if (d < 0) n = -n, d = -d;
  if (n == 0) {
    drop();
    return;
  }
  UInt128 un = n < 0 ? UInt128(0) - static_cast<UInt128>(n) : static_cast<UInt128>(n);
  auto ud = static_cast<UInt128>(d);
  UInt128 g = (ud & (ud - 1)) == 0 ? UInt128(1) << std::min(ctz128(un), ctz128(ud)) : gcd128(un, ud);
  if (g != 1) {
    un /= g;
    ud /= g;
  }
  if (un <= static_cast<UInt128>(kMax) && ud <= static_cast<UInt128>(kMax)) {
    drop();
    n_ = n < 0 ? -static_cast<int64_t>(un) : static_cast<int64_t>(un);
    d_ = static_cast<int64_t>(ud);
    return;
  }
  Int128 sn = n < 0 ? -static_cast<Int128>(un) : static_cast<Int128>(un);
  if ((ud & (ud - 1)) == 0) {
    set_dyadic(big_of(sn), -ctz128(ud));
    return;
  }
  set(BigRational(big_of(sn), big_of(static_cast<Int128>(ud))));
}

void Rational::set_dyadic(BigInt m, int64_t e) {
  if (m.is_zero()) {
    drop();
    return;
  }
  make_odd(m, e);
  if (fits(m)) {
    if (e <= 0 && e >= -62) {
      drop();
      n_ = static_cast<int64_t>(m);
      d_ = int64_t(1) << -e;
      return;
    }
    if (e > 0 && e < 63) {
      auto v = static_cast<int64_t>(m);
      if (v <= (kMax >> e) && v >= -(kMax >> e)) {
        drop();
        n_ = v * (int64_t(1) << e);
        d_ = 1;
        return;
      }
    }
  }
  if (!small() && heap()->dyadic) {
    heap()->m = std::move(m);
    heap()->e = e;
    return;
  }
  auto* h = new Heap;
  h->dyadic = true;
  h->m = std::move(m);
  h->e = e;
  set_heap(h);
}

void Rational::set(const BigRational& q) {
  const BigInt& n = boost::multiprecision::numerator(q);
  const BigInt& d = boost::multiprecision::denominator(q);
  if (fits(n) && d <= kMax) {
    drop();
    n_ = static_cast<int64_t>(n);
    d_ = static_cast<int64_t>(d);
    if (n_ == 0) d_ = 1;
    return;
  }
  unsigned low = lsb(d);
  if (msb(d) == low) {
    set_dyadic(n, -static_cast<int64_t>(low));
    return;
  }
  auto* h = new Heap;
  h->q.emplace(q);
  set_heap(h);
}

Rational::Rational(const BigInt& n, const BigInt& d) {
  if (fits(n) && fits(d)) {
    set_ratio(static_cast<int64_t>(n), static_cast<int64_t>(d));
    return;
  }
  if (d.is_zero()) throw std::overflow_error("division by zero");
  set(d.sign() < 0 ? BigRational(BigInt(-n), BigInt(-d)) : BigRational(n, d));
}

Rational::Rational(double v) {
  if (!std::isfinite(v)) {
    set(BigRational(v));  // what cpp_rational does with it
    return;
  }
  if (v == 0) return;
  int ex = 0;
  double f = std::frexp(v, &ex);  // v = f * 2^ex, 0.5 <= |f| < 1
  auto m = static_cast<int64_t>(std::ldexp(f, 53));
  set_dyadic(BigInt(m), int64_t(ex) - 53);
}

bool Rational::as_dyadic(BigInt& m, int64_t& e) const {
  if (small()) {
    if ((d_ & (d_ - 1)) != 0) return false;
    m = n_;
    e = -__builtin_ctzll(static_cast<uint64_t>(d_));
    if (n_ != 0 && d_ == 1) make_odd(m, e);
    return true;
  }
  if (!heap()->dyadic) return false;
  m = heap()->m;
  e = heap()->e;
  return true;
}

BigRational Rational::to_big() const {
  if (small()) return BigRational(BigInt(n_), BigInt(d_));
  const Heap& h = *heap();
  if (!h.dyadic) return *h.q;
  if (h.e >= 0) return BigRational(BigInt(h.m << static_cast<unsigned>(h.e)));
  return BigRational(h.m, BigInt(BigInt(1) << static_cast<unsigned>(-h.e)));
}

Rational::operator double() const {
  constexpr int64_t k53 = int64_t(1) << 53;
  if (small() && n_ <= k53 && n_ >= -k53 && d_ <= k53)
    return static_cast<double>(n_) / static_cast<double>(d_);  // exact operands: one correctly rounded division
  if (!small() && heap()->dyadic) {
    const Heap& h = *heap();
    if (h.m <= k53 && h.m >= -k53 && h.e >= -1000 && h.e <= 1000)
      return std::ldexp(static_cast<double>(static_cast<int64_t>(h.m)), static_cast<int>(h.e));  // exact
  }
  return static_cast<double>(to_big());
}

std::string Rational::text() const {
  if (small()) return d_ == 1 ? std::to_string(n_) : std::to_string(n_) + "/" + std::to_string(d_);
  const Heap& h = *heap();
  if (h.dyadic) {
    if (h.e >= 0) return BigInt(h.m << static_cast<unsigned>(h.e)).str();
    return h.m.str() + "/" + BigInt(BigInt(1) << static_cast<unsigned>(-h.e)).str();
  }
  const BigInt& n = boost::multiprecision::numerator(*h.q);
  const BigInt& d = boost::multiprecision::denominator(*h.q);
  if (d == 1) return n.str();
  return n.str() + "/" + d.str();
}

bool Rational::equal(const Rational& o) const {
  if (small() || o.small()) return n_ == o.n_ && d_ == o.d_ && small() && o.small();
  const Heap &a = *heap(), &b = *o.heap();
  if (a.dyadic != b.dyadic) return false;
  return a.dyadic ? a.e == b.e && a.m == b.m : *a.q == *b.q;
}

int Rational::compare(const Rational& o) const {
  if (small() && o.small()) {
    Int128 l = Int128(n_) * o.d_, r = Int128(o.n_) * d_;
    return (l > r) - (l < r);
  }
  return to_big().compare(o.to_big());
}

Rational& Rational::operator+=(const Rational& o) {
  if (small() && o.small()) {
    if (d_ == o.d_) {
      set_ratio(Int128(n_) + o.n_, d_);
    } else {
      set_ratio(Int128(n_) * o.d_ + Int128(o.n_) * d_, Int128(d_) * o.d_);
    }
    return *this;
  }
  if (o.is_zero()) return *this;
  if (is_zero()) return *this = o;
  BigInt mo;
  int64_t eo = 0;
  if (!small() && heap()->dyadic && o.as_dyadic(mo, eo)) {
    // In place: align the exponents and add; m stays a multiple of 2^min(e).
    Heap& h = *heap();
    BigInt m = std::move(h.m);
    int64_t e = h.e;
    if (e == eo) {
      m += mo;
    } else if (e < eo) {
      m += mo << static_cast<unsigned>(eo - e);
    } else {
      m <<= static_cast<unsigned>(e - eo);
      m += mo;
      e = eo;
    }
    set_dyadic(std::move(m), e);
    return *this;
  }
  BigInt m;
  int64_t e = 0;
  if (as_dyadic(m, e) && o.as_dyadic(mo, eo)) {
    if (e < eo) {
      m += mo << static_cast<unsigned>(eo - e);
    } else {
      m <<= static_cast<unsigned>(e - eo);
      m += mo;
      e = eo;
    }
    set_dyadic(std::move(m), e);
    return *this;
  }
  set(to_big() + o.to_big());
  return *this;
}

Rational& Rational::operator-=(const Rational& o) { return *this += -o; }

Rational& Rational::operator*=(const Rational& o) {
  if (small() && o.small()) {
    if (n_ == 0 || o.n_ == 0) {
      drop();
      return *this;
    }
    auto g1 = static_cast<int64_t>(std::gcd(static_cast<uint64_t>(n_ < 0 ? -n_ : n_), static_cast<uint64_t>(o.d_)));
    auto g2 = static_cast<int64_t>(std::gcd(static_cast<uint64_t>(o.n_ < 0 ? -o.n_ : o.n_), static_cast<uint64_t>(d_)));
    Int128 n = Int128(n_ / g1) * (o.n_ / g2), d = Int128(d_ / g2) * (o.d_ / g1);
    set_ratio(n, d);  // already in lowest terms: set_ratio's gcd is 1
    return *this;
  }
  if (is_zero() || o.is_zero()) {
    drop();
    return *this;
  }
  BigInt mo;
  int64_t eo = 0;
  if (!small() && heap()->dyadic && o.as_dyadic(mo, eo)) {
    Heap& h = *heap();
    BigInt m = std::move(h.m);
    if (mo != 1) m *= mo;  // odd times odd: no factor 2 to strip
    set_dyadic(std::move(m), h.e + eo);
    return *this;
  }
  BigInt m;
  int64_t e = 0;
  if (as_dyadic(m, e) && o.as_dyadic(mo, eo)) {
    m *= mo;
    set_dyadic(std::move(m), e + eo);
    return *this;
  }
  set(to_big() * o.to_big());
  return *this;
}

Rational& Rational::operator/=(const Rational& o) {
  if (small() && o.small() && o.n_ != 0) {
    Rational inv;
    inv.n_ = o.n_ < 0 ? -o.d_ : o.d_;
    inv.d_ = o.n_ < 0 ? -o.n_ : o.n_;
    return *this *= inv;
  }
  set(to_big() / o.to_big());  // division by zero: what cpp_rational does
  return *this;
}

Rational Rational::operator-() const {
  Rational r(*this);
  if (r.small()) {
    r.n_ = -r.n_;
  } else if (r.heap()->dyadic) {
    r.heap()->m = -r.heap()->m;
  } else {
    *r.heap()->q = -*r.heap()->q;
  }
  return r;
}

void Rational::add_product(const Rational& a, const Rational& b) {
  // The hot case of propagation: a dyadic weight times 1/2^k (or any
  // power of two) added into a dyadic or zero sum, without a temporary.
  if (!a.small() && a.heap()->dyadic && b.small() && (b.n_ == 1 || b.n_ == -1) && (b.d_ & (b.d_ - 1)) == 0 &&
      (is_zero() || (!small() && heap()->dyadic)) && this != &a) {
    int64_t e1 = a.heap()->e - __builtin_ctzll(static_cast<uint64_t>(b.d_));
    if (is_zero()) {
      BigInt m = a.heap()->m;
      if (b.n_ < 0) m = -m;
      set_dyadic(std::move(m), e1);
      return;
    }
    Heap& h = *heap();
    const BigInt& ma = a.heap()->m;
    BigInt m = std::move(h.m);
    int64_t e = h.e;
    if (e > e1) {
      m <<= static_cast<unsigned>(e - e1);
      e = e1;
    }
    if (e == e1) {
      if (b.n_ > 0) {
        m += ma;
      } else {
        m -= ma;
      }
    } else if (b.n_ > 0) {
      m += ma << static_cast<unsigned>(e1 - e);
    } else {
      m -= ma << static_cast<unsigned>(e1 - e);
    }
    set_dyadic(std::move(m), e);
    return;
  }
  *this += a * b;
}

std::ostream& operator<<(std::ostream& os, const Rational& r) { return os << r.text(); }

std::string exact_text(const Rational& w) { return w.text(); }

std::string exact_text(double w) { return Num::inexact(w).to_string(); }

Num to_num(double w) { return Num::inexact(w); }

Num to_num(const Rational& w) {
  if (w.form() == Rational::Form::Small) return Num::ratio(w.small_num(), w.small_den());
  return Num::inexact(static_cast<double>(w));
}

size_t weight_hash(const Rational& w) { return std::hash<std::string>()(w.text()); }

}  // namespace pg::support
