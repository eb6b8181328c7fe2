#include "support/num.hpp"

#include <atomic>
#include <cassert>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <numeric>

namespace pg::support {
namespace {
__extension__ typedef __int128 i128;
std::atomic<bool> g_exact{false};

bool fits(i128 v) { return v >= INT64_MIN + 1 && v <= INT64_MAX; }
bool fits(const BigInt& v) {
  static const BigInt lo(INT64_MIN + 1), hi(INT64_MAX);
  return v >= lo && v <= hi;
}

i128 gcd128(i128 a, i128 b) {
  if (a < 0) a = -a;
  if (b < 0) b = -b;
  while (b != 0) {
    i128 t = a % b;
    a = b;
    b = t;
  }
  return a;
}

BigInt big_of(i128 v) {
  bool neg = v < 0;
  __extension__ unsigned __int128 m = neg ? static_cast<unsigned __int128>(-(v + 1)) + 1 : static_cast<unsigned __int128>(v);
  BigInt r = BigInt(static_cast<uint64_t>(m >> 64));
  r <<= 64;
  r += static_cast<uint64_t>(m);
  return neg ? BigInt(-r) : r;
}

// n/d (d != 0) as a Num: inline when it fits; else unbounded under exact
// arithmetic (or when `exact` is forced), a double otherwise.
Num make(i128 n, i128 d, bool exact = false) {
  if (d < 0) {
    n = -n;
    d = -d;
  }
  i128 g = d == 1 ? 1 : gcd128(n, d);
  if (g > 1) {
    n /= g;
    d /= g;
  }
  if (fits(n) && fits(d)) return Num::ratio(static_cast<int64_t>(n), static_cast<int64_t>(d));
  if (exact || exact_arithmetic()) return Num::from_rational(BigRational(big_of(n), big_of(d)));
  return Num::inexact(static_cast<double>(n) / static_cast<double>(d));
}

size_t hash_int(const BigInt& v) {
  size_t h = v.sign() < 0 ? 0x9e3779b97f4a7c15ull : 0;
  const auto& be = v.backend();
  for (size_t i = 0; i < be.size(); ++i) h = (h ^ std::hash<uint64_t>()(be.limbs()[i])) * 1099511628211ull;
  return h;
}
}  // namespace

void set_exact_arithmetic(bool exact) { g_exact.store(exact, std::memory_order_relaxed); }
bool exact_arithmetic() { return g_exact.load(std::memory_order_relaxed); }

// An unbounded value, shared by the Nums that hold it.
struct Num::Big {
  mutable std::atomic<uint32_t> refs{1};
  BigRational v;
  explicit Big(BigRational&& r) : v(std::move(r)) {}
};

const Num::Big& Num::big() const { return *reinterpret_cast<const Big*>(n_); }
void Num::retain() const { big().refs.fetch_add(1, std::memory_order_relaxed); }
void Num::release() {
  const Big* b = &big();
  if (b->refs.fetch_sub(1, std::memory_order_acq_rel) == 1) delete b;
}

Num Num::make_big(BigRational&& r) {
  Num x;
  x.n_ = reinterpret_cast<int64_t>(new Big(std::move(r)));
  x.d_ = kBig;
  return x;
}

Num Num::ratio(int64_t n, int64_t d) {
  Num r;
  if (d < 0) {
    n = -n;
    d = -d;
  }
  int64_t g = std::gcd(n < 0 ? -n : n, d);
  if (g > 1) {
    n /= g;
    d /= g;
  }
  r.n_ = n;
  r.d_ = d;
  return r;
}

Num Num::inexact(double v) {
  Num r;
  std::memcpy(&r.n_, &v, sizeof v);
  r.d_ = 0;
  return r;
}

Num Num::from_rational(const BigRational& r) {
  const BigInt& n = boost::multiprecision::numerator(r);
  const BigInt& d = boost::multiprecision::denominator(r);
  if (fits(n) && fits(d)) {
    Num x;
    x.n_ = static_cast<int64_t>(n);
    x.d_ = static_cast<int64_t>(d);
    return x;
  }
  return make_big(BigRational(r));
}

std::optional<Num> Num::parse(std::string_view t, std::string* why) {
  auto fail = [&](const std::string& m) -> std::optional<Num> {
    if (why) *why = m;
    return std::nullopt;
  };
  // digits [. digits] [e|E [+-] digits]
  std::string mant;  // the digits, without the point and leading zeros
  int64_t frac = 0;  // digits after the point
  size_t i = 0;
  bool any = false;
  auto digit = [&](char c) {
    if (!mant.empty() || c != '0') mant.push_back(c);
    any = true;
  };
  while (i < t.size() && t[i] >= '0' && t[i] <= '9') digit(t[i++]);
  if (i < t.size() && t[i] == '.') {
    ++i;
    while (i < t.size() && t[i] >= '0' && t[i] <= '9') digit(t[i++]), ++frac;
  }
  if (!any) return fail("is malformed");
  int64_t exp = 0;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    int sgn = 1;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) sgn = t[i++] == '-' ? -1 : 1;
    bool ed = false;
    while (i < t.size() && t[i] >= '0' && t[i] <= '9') {
      if (exp < 1000000000) exp = exp * 10 + (t[i] - '0');  // far beyond any double: the range check rejects it
      ++i;
      ed = true;
    }
    if (!ed) return fail("is malformed");
    exp *= sgn;
  }
  if (i != t.size()) return fail("is malformed");
  if (t.size() > kMaxLiteral)
    return fail("has " + std::to_string(t.size()) + " characters, more than the " + std::to_string(kMaxLiteral) +
                " a number may have");
  if (mant.empty()) return Num(0);
  // Range: the literal must be a finite, non-zero double (denormals are fine).
  errno = 0;
  double v = std::strtod(std::string(t).c_str(), nullptr);
  if (std::isinf(v)) return fail("is out of range: larger than the largest double (about 1.8e308)");
  if (v == 0) return fail("is out of range: not 0, but smaller than the smallest double (about 4.9e-324)");
  // Exact value mant * 10^scale; |scale| is bounded by the range check.
  int64_t scale = exp - frac;
  if (mant.size() <= 18 && scale >= -18 && scale <= 18) {
    i128 n = static_cast<i128>(std::strtoll(mant.c_str(), nullptr, 10)), d = 1;
    for (int64_t k = 0; k < scale; ++k) n *= 10;
    for (int64_t k = 0; k < -scale; ++k) d *= 10;
    return make(n, d, true);
  }
  BigInt n(mant);
  BigInt p = boost::multiprecision::pow(BigInt(10), static_cast<unsigned>(scale < 0 ? -scale : scale));
  return from_rational(scale >= 0 ? BigRational(n * p) : BigRational(n, p));
}

BigInt Num::num() const {
  if (small()) return BigInt(n_);
  if (d_ == kBig) return boost::multiprecision::numerator(big().v);
  return boost::multiprecision::numerator(rational());
}

BigInt Num::den() const {
  if (small()) return BigInt(d_);
  if (d_ == kBig) return boost::multiprecision::denominator(big().v);
  return boost::multiprecision::denominator(rational());
}

std::optional<int64_t> Num::as_int64() const {
  if (small() && d_ == 1) return n_;
  return std::nullopt;
}

BigRational Num::rational() const {
  if (small()) return d_ == 1 ? BigRational(n_) : BigRational(BigInt(n_), BigInt(d_));
  if (d_ == kBig) return big().v;
  double v = dbl();
  assert(std::isfinite(v));
  return std::isfinite(v) ? BigRational(v) : BigRational(0);
}

double Num::to_double() const {
  if (small()) return static_cast<double>(n_) / static_cast<double>(d_);
  if (d_ == kBig) return static_cast<double>(big().v);
  return dbl();
}

bool Num::is_integer() const {
  if (small()) return d_ == 1;
  if (d_ == kBig) return boost::multiprecision::denominator(big().v) == 1;
  double v = dbl();
  return v > -9.2e18 && v < 9.2e18 && v == static_cast<double>(static_cast<int64_t>(v));  // NaN: false
}

int Num::sign() const {
  if (small()) return n_ > 0 ? 1 : n_ < 0 ? -1 : 0;
  if (d_ == kBig) return big().v.sign();
  double v = dbl();
  return v > 0 ? 1 : v < 0 ? -1 : 0;
}

Num Num::add_general(const Num& a, const Num& b) {
  if (a.small() && b.small()) {
    int64_t r;
    if (a.d_ == 1 && b.d_ == 1 && !__builtin_add_overflow(a.n_, b.n_, &r) && r != INT64_MIN) return Num(r);
    if (a.d_ == 1 && b.d_ == 1) return make(i128(a.n_) + b.n_, 1);
    return make(i128(a.n_) * b.d_ + i128(b.n_) * a.d_, i128(a.d_) * b.d_);
  }
  if (a.exact() && b.exact() && exact_arithmetic()) return Num::from_rational(a.rational() + b.rational());
  return Num::inexact(a.to_double() + b.to_double());
}
Num operator-(const Num& a, const Num& b) { return a + (-b); }
Num operator*(const Num& a, const Num& b) {
  if (a.small() && b.small()) {
    int64_t r;
    if (a.d_ == 1 && b.d_ == 1 && !__builtin_mul_overflow(a.n_, b.n_, &r) && r != INT64_MIN) return Num(r);
    return make(i128(a.n_) * b.n_, i128(a.d_) * b.d_);
  }
  if (a.exact() && b.exact() && exact_arithmetic()) return Num::from_rational(a.rational() * b.rational());
  return Num::inexact(a.to_double() * b.to_double());
}
Num operator/(const Num& a, const Num& b) {
  if (b.is_zero() || !a.exact() || !b.exact()) return Num::inexact(a.to_double() / b.to_double());
  if (a.small() && b.small()) return make(i128(a.n_) * b.d_, i128(a.d_) * b.n_);
  if (exact_arithmetic()) return Num::from_rational(a.rational() / b.rational());
  return Num::inexact(a.to_double() / b.to_double());
}
Num Num::operator-() const {
  if (small()) {
    Num r = *this;
    r.n_ = -n_;
    return r;
  }
  if (d_ == kBig) return make_big(-big().v);
  return inexact(-dbl());
}

int Num::compare_general(const Num& o) const {
  if (small() && o.small()) {
    if (d_ == 1 && o.d_ == 1) return n_ < o.n_ ? -1 : n_ > o.n_ ? 1 : 0;
    i128 l = i128(n_) * o.d_, r = i128(o.n_) * d_;
    return l < r ? -1 : l > r ? 1 : 0;
  }
  if (exact() && o.exact()) {
    BigRational l = rational(), r = o.rational();
    return l < r ? -1 : l > r ? 1 : 0;
  }
  double a = to_double(), b = o.to_double();
  return a < b ? -1 : a > b ? 1 : 0;
}

bool Num::identical_general(const Num& o) const {
  if (d_ == kBig || o.d_ == kBig) return d_ == o.d_ && (n_ == o.n_ || big().v == o.big().v);
  return n_ == o.n_ && d_ == o.d_;
}

size_t Num::hash() const {
  if (small()) return std::hash<int64_t>()(n_) * 1000003u ^ std::hash<int64_t>()(d_);
  if (d_ == kBig)
    return hash_int(boost::multiprecision::numerator(big().v)) * 1000003u ^
           hash_int(boost::multiprecision::denominator(big().v));
  return std::hash<uint64_t>()(static_cast<uint64_t>(n_)) ^ 0x9e3779b97f4a7c15ull;
}

std::string Num::fraction() const {
  if (!exact()) return to_string();
  if (small()) return d_ == 1 ? std::to_string(n_) : std::to_string(n_) + "/" + std::to_string(d_);
  const BigInt& n = boost::multiprecision::numerator(big().v);
  const BigInt& d = boost::multiprecision::denominator(big().v);
  return d == 1 ? n.str() : n.str() + "/" + d.str();
}

std::string Num::to_string() const {
  if (!exact()) {
    const double v = dbl();
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char buf[64];
    for (int prec = 1; prec <= 17; ++prec) {
      std::snprintf(buf, sizeof buf, "%.*g", prec, v);
      if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
  }
  // Terminating decimal iff d = 2^a 5^b; printed so when it has at most 18 decimals.
  if (small()) {
    if (d_ == 1) return std::to_string(n_);
    int64_t d = d_;
    int twos = 0, fives = 0;
    while (d % 2 == 0) d /= 2, ++twos;
    while (d % 5 == 0) d /= 5, ++fives;
    if (d != 1) return fraction();
    int digits = twos > fives ? twos : fives;
    if (digits > 18) return fraction();
    i128 scale = 1;
    for (int i = 0; i < digits; ++i) scale *= 10;
    i128 scaled = i128(n_) * (scale / d_);
    bool neg = scaled < 0;
    if (neg) scaled = -scaled;
    i128 ip = scaled / scale, fp = scaled % scale;
    std::string f(static_cast<size_t>(digits), '0');
    for (int i = digits - 1; i >= 0; --i) {
      f[static_cast<size_t>(i)] = static_cast<char>('0' + static_cast<int>(fp % 10));
      fp /= 10;
    }
    return (neg ? "-" : "") + std::to_string(static_cast<int64_t>(ip)) + "." + f;
  }
  BigInt d = den();
  if (d == 1) return fraction();
  int twos = 0, fives = 0;
  while (twos <= 18 && d % 2 == 0) d /= 2, ++twos;
  while (fives <= 18 && d % 5 == 0) d /= 5, ++fives;
  if (d != 1) return fraction();
  int digits = twos > fives ? twos : fives;
  if (digits > 18) return fraction();
  BigInt scale = boost::multiprecision::pow(BigInt(10), static_cast<unsigned>(digits));
  BigInt scaled = num() * (scale / den());
  bool neg = scaled < 0;
  if (neg) scaled = -scaled;
  BigInt ip = scaled / scale, fp = scaled % scale;
  std::string f = fp.str();
  return (neg ? "-" : "") + ip.str() + "." + std::string(static_cast<size_t>(digits) - f.size(), '0') + f;
}

int compare_doubles(double a, double b) {
  if (a == b) return 0;
  if (std::isinf(a) || std::isinf(b)) return a < b ? -1 : 1;
  double m = std::fmax(1.0, std::fmax(std::fabs(a), std::fabs(b)));
  if (std::fabs(a - b) <= kCompareTolerance * m) return 0;
  return a < b ? -1 : 1;
}

int compare_values(const Num& a, const Num& b) {
  if (exact_arithmetic()) return a.compare(b);
  if (a.identical(b)) return 0;
  return compare_doubles(a.to_double(), b.to_double());
}

}  // namespace pg::support
