// Num: the value of a number in a pGOLOG term. Exact rational (64-bit
// numerator/denominator, lowest terms) while it fits; a double once an
// operation overflows (then `exact()` is false). Decimal literals are exact.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace pg::support {

class Num {
 public:
  Num() = default;
  Num(int64_t n) : n_(n) {}  // NOLINT: implicit from integers is natural here
  // n/d in lowest terms; d != 0.
  static Num ratio(int64_t n, int64_t d);
  static Num inexact(double v);
  // Parses an unsigned decimal literal ("10", "0.95", "1e-3") exactly.
  static std::optional<Num> parse(std::string_view text);

  bool exact() const { return d_ != 0; }
  // Numerator and denominator of an exact value.
  int64_t num() const { return n_; }
  int64_t den() const { return d_; }
  double to_double() const;
  bool is_integer() const {
    if (exact()) return d_ == 1;
    double v = dbl();
    return v > -9.2e18 && v < 9.2e18 && v == static_cast<double>(static_cast<int64_t>(v));  // NaN: false
  }
  // An inexact not-a-number (from inf - inf, 0 * inf, ...).
  bool is_nan() const { return !exact() && dbl() != dbl(); }
  bool is_zero() const { return exact() ? n_ == 0 : dbl() == 0.0; }
  int sign() const;

  friend Num operator+(const Num& a, const Num& b);
  friend Num operator-(const Num& a, const Num& b);
  friend Num operator*(const Num& a, const Num& b);
  // Division by zero is the caller's to check (see is_zero); it returns inexact inf.
  friend Num operator/(const Num& a, const Num& b);
  Num operator-() const;

  // Three-way numeric comparison (exact when both are exact).
  int compare(const Num& o) const;
  friend bool operator==(const Num& a, const Num& b) { return a.compare(b) == 0; }
  friend bool operator<(const Num& a, const Num& b) { return a.compare(b) < 0; }
  friend bool operator<=(const Num& a, const Num& b) { return a.compare(b) <= 0; }
  friend bool operator>(const Num& a, const Num& b) { return a.compare(b) > 0; }
  friend bool operator>=(const Num& a, const Num& b) { return a.compare(b) >= 0; }

  // Identity for interning: exact values by (n, d), inexact by bit pattern.
  bool identical(const Num& o) const;
  size_t hash() const;

  // Source form: integers "10", terminating decimals "0.95", else "1/3";
  // inexact values with up to 17 significant digits.
  std::string to_string() const;
  // "n/d" in lowest terms (or "n") for exact values.
  std::string fraction() const;

 private:
  // Exact: n_/d_ with d_ >= 1. Inexact: d_ == 0 and n_ holds the bits of the
  // double (16 bytes in all: numbers sit in every term node and transition).
  double dbl() const {
    double v;
    __builtin_memcpy(&v, &n_, sizeof v);
    return v;
  }
  int64_t n_ = 0;
  int64_t d_ = 1;
};

}  // namespace pg::support
