#include "support/num.hpp"

#include <cmath>
#include <cstring>
#include <functional>
#include <numeric>

namespace pg::support {
namespace {
__extension__ typedef __int128 i128;

bool fits(i128 v) { return v >= INT64_MIN + 1 && v <= INT64_MAX; }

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

Num make(i128 n, i128 d) {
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
  return Num::inexact(static_cast<double>(n) / static_cast<double>(d));
}
}  // namespace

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

std::optional<Num> Num::parse(std::string_view t) {
  // digits [. digits] [e|E [+-] digits]
  i128 n = 0, d = 1;
  size_t i = 0;
  bool any = false, overflow = false;
  auto push_digit = [&](int dig) {
    if (n > (i128(1) << 100)) overflow = true;
    n = n * 10 + dig;
  };
  while (i < t.size() && t[i] >= '0' && t[i] <= '9') push_digit(t[i++] - '0'), any = true;
  if (i < t.size() && t[i] == '.') {
    ++i;
    while (i < t.size() && t[i] >= '0' && t[i] <= '9') {
      push_digit(t[i++] - '0');
      if (d > (i128(1) << 100)) overflow = true;
      d *= 10;
      any = true;
    }
  }
  if (!any) return std::nullopt;
  int exp = 0;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    int sgn = 1;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) sgn = t[i++] == '-' ? -1 : 1;
    bool ed = false;
    while (i < t.size() && t[i] >= '0' && t[i] <= '9') {
      exp = exp * 10 + (t[i++] - '0');
      if (exp > 400) exp = 400;
      ed = true;
    }
    if (!ed) return std::nullopt;
    exp *= sgn;
  }
  if (i != t.size()) return std::nullopt;
  if (!overflow && exp >= -30 && exp <= 30) {
    for (int k = 0; k < exp && !overflow; ++k) {
      if (n > (i128(1) << 100)) overflow = true;
      n *= 10;
    }
    for (int k = 0; k < -exp && !overflow; ++k) {
      if (d > (i128(1) << 100)) overflow = true;
      d *= 10;
    }
    if (!overflow) return make(n, d);
  }
  return Num::inexact(std::strtod(std::string(t).c_str(), nullptr));
}

double Num::to_double() const { return exact() ? static_cast<double>(n_) / static_cast<double>(d_) : dbl(); }

int Num::sign() const {
  if (exact()) return n_ > 0 ? 1 : n_ < 0 ? -1 : 0;
  double v = dbl();
  return v > 0 ? 1 : v < 0 ? -1 : 0;
}

Num operator+(const Num& a, const Num& b) {
  if (a.exact() && b.exact()) {
    int64_t r;
    if (a.d_ == 1 && b.d_ == 1 && !__builtin_add_overflow(a.n_, b.n_, &r) && r != INT64_MIN) return Num(r);
    if (a.d_ == 1 && b.d_ == 1) return make(i128(a.n_) + b.n_, 1);
    return make(i128(a.n_) * b.d_ + i128(b.n_) * a.d_, i128(a.d_) * b.d_);
  }
  return Num::inexact(a.to_double() + b.to_double());
}
Num operator-(const Num& a, const Num& b) { return a + (-b); }
Num operator*(const Num& a, const Num& b) {
  if (a.exact() && b.exact()) {
    int64_t r;
    if (a.d_ == 1 && b.d_ == 1 && !__builtin_mul_overflow(a.n_, b.n_, &r) && r != INT64_MIN) return Num(r);
    return make(i128(a.n_) * b.n_, i128(a.d_) * b.d_);
  }
  return Num::inexact(a.to_double() * b.to_double());
}
Num operator/(const Num& a, const Num& b) {
  if (a.exact() && b.exact() && b.n_ != 0) return make(i128(a.n_) * b.d_, i128(a.d_) * b.n_);
  return Num::inexact(a.to_double() / b.to_double());
}
Num Num::operator-() const {
  if (exact()) {
    Num r = *this;
    r.n_ = -n_;
    return r;
  }
  return inexact(-dbl());
}

int Num::compare(const Num& o) const {
  if (exact() && o.exact()) {
    if (d_ == 1 && o.d_ == 1) return n_ < o.n_ ? -1 : n_ > o.n_ ? 1 : 0;
    i128 l = i128(n_) * o.d_, r = i128(o.n_) * d_;
    return l < r ? -1 : l > r ? 1 : 0;
  }
  double a = to_double(), b = o.to_double();
  return a < b ? -1 : a > b ? 1 : 0;
}

bool Num::identical(const Num& o) const { return n_ == o.n_ && d_ == o.d_; }

size_t Num::hash() const {
  if (exact()) return std::hash<int64_t>()(n_) * 1000003u ^ std::hash<int64_t>()(d_);
  return std::hash<uint64_t>()(static_cast<uint64_t>(n_)) ^ 0x9e3779b97f4a7c15ull;
}

std::string Num::fraction() const {
  if (!exact()) return to_string();
  if (d_ == 1) return std::to_string(n_);
  return std::to_string(n_) + "/" + std::to_string(d_);
}

std::string Num::to_string() const {
  if (!exact()) {
    const double v_ = dbl();
    if (std::isinf(v_)) return v_ > 0 ? "inf" : "-inf";
    char buf[64];
    for (int prec = 1; prec <= 17; ++prec) {
      std::snprintf(buf, sizeof buf, "%.*g", prec, v_);
      if (std::strtod(buf, nullptr) == v_) break;
    }
    return buf;
  }
  if (d_ == 1) return std::to_string(n_);
  // Terminating decimal iff d = 2^a 5^b.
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
  std::string frac(static_cast<size_t>(digits), '0');
  for (int i = digits - 1; i >= 0; --i) {
    frac[static_cast<size_t>(i)] = static_cast<char>('0' + static_cast<int>(fp % 10));
    fp /= 10;
  }
  return (neg ? "-" : "") + std::to_string(static_cast<int64_t>(ip)) + "." + frac;
}

}  // namespace pg::support
