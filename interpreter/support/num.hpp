// Num: the value of a number in a pGOLOG term. An exact rational in lowest
// terms: 64-bit numerator/denominator inline while they fit (the fast path),
// else an unbounded cpp_rational held by reference count. When an operation
// overflows 64 bits, exact arithmetic (--exact, see set_exact_arithmetic)
// promotes to the unbounded form; the default double mode gives an inexact
// double instead (then `exact()` is false). Decimal literals are always exact.
#pragma once
#include <boost/multiprecision/cpp_int.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace pg::support {

using BigInt = boost::multiprecision::cpp_int;
using BigRational = boost::multiprecision::cpp_rational;

// The arithmetic of the process: false (the default) is double mode, true is
// --exact. Decides what an overflow becomes and how compare_values compares.
void set_exact_arithmetic(bool exact);
bool exact_arithmetic();

class Num {
 public:
  Num() = default;
  Num(int64_t n) : n_(n) {}  // NOLINT: implicit from integers is natural here
  Num(const Num& o) : n_(o.n_), d_(o.d_) {
    if (d_ == kBig) retain();
  }
  Num(Num&& o) noexcept : n_(o.n_), d_(o.d_) {
    o.n_ = 0;
    o.d_ = 1;
  }
  Num& operator=(const Num& o) {
    if (this != &o) {
      if (o.d_ == kBig) o.retain();
      if (d_ == kBig) release();
      n_ = o.n_;
      d_ = o.d_;
    }
    return *this;
  }
  Num& operator=(Num&& o) noexcept {
    if (this != &o) {
      if (d_ == kBig) release();
      n_ = o.n_;
      d_ = o.d_;
      o.n_ = 0;
      o.d_ = 1;
    }
    return *this;
  }
  ~Num() {
    if (d_ == kBig) release();
  }

  // n/d in lowest terms; d != 0.
  static Num ratio(int64_t n, int64_t d);
  static Num inexact(double v);
  // The exact value of a rational (inline when it fits in 64 bits).
  static Num from_rational(const BigRational& r);
  // Parses an unsigned decimal literal ("10", "0.95", "1e-3") exactly. Gives
  // nullopt for malformed text and for a literal out of the range of a double
  // (|v| > DBL_MAX, or not zero but rounding to 0) or longer than
  // kMaxLiteral characters; then `*why` (if given) says which, as a phrase
  // to follow "number '1e400' " ("is out of range: ...").
  static std::optional<Num> parse(std::string_view text, std::string* why = nullptr);
  static constexpr size_t kMaxLiteral = 1000;

  bool exact() const { return d_ != 0; }
  // Exact and held inline (64-bit numerator and denominator).
  bool small() const { return d_ > 0; }
  // Numerator and denominator of an exact value.
  BigInt num() const;
  BigInt den() const;
  // An exact integer that fits in 64 bits.
  std::optional<int64_t> as_int64() const;
  // The exact value (an inexact value converts exactly from its double).
  BigRational rational() const;
  double to_double() const;
  bool is_integer() const;
  // An inexact not-a-number (from inf - inf, 0 * inf, ...).
  bool is_nan() const { return d_ == 0 && dbl() != dbl(); }
  bool is_zero() const { return d_ == 0 ? dbl() == 0.0 : n_ == 0 && d_ > 0; }
  int sign() const;

  // Two 64-bit integers inline (the times of most programs); the rest out of line.
  friend Num operator+(const Num& a, const Num& b) {
    int64_t r;
    if (a.d_ == 1 && b.d_ == 1 && !__builtin_add_overflow(a.n_, b.n_, &r) && r != INT64_MIN) return Num(r);
    return add_general(a, b);
  }
  friend Num operator-(const Num& a, const Num& b);
  friend Num operator*(const Num& a, const Num& b);
  // Division by zero is the caller's to check (see is_zero); it returns inexact inf.
  friend Num operator/(const Num& a, const Num& b);
  Num operator-() const;

  // Three-way numeric comparison, exact when both are exact (no tolerance:
  // for ordering; user-level comparisons go through compare_values).
  int compare(const Num& o) const {
    if (d_ == 1 && o.d_ == 1) return n_ < o.n_ ? -1 : n_ > o.n_ ? 1 : 0;
    return compare_general(o);
  }
  friend bool operator==(const Num& a, const Num& b) { return a.compare(b) == 0; }
  friend bool operator<(const Num& a, const Num& b) { return a.compare(b) < 0; }
  friend bool operator<=(const Num& a, const Num& b) { return a.compare(b) <= 0; }
  friend bool operator>(const Num& a, const Num& b) { return a.compare(b) > 0; }
  friend bool operator>=(const Num& a, const Num& b) { return a.compare(b) >= 0; }

  // Identity for interning: exact values by value, inexact by bit pattern.
  bool identical(const Num& o) const {
    if (d_ != kBig && o.d_ != kBig) return n_ == o.n_ && d_ == o.d_;
    return identical_general(o);
  }
  // The value as an int64_t when it is an exact integer held inline.
  bool small_integer(int64_t& v) const {
    if (d_ != 1) return false;
    v = n_;
    return true;
  }
  size_t hash() const;

  // Source form: integers "10", terminating decimals "0.95", else "1/3";
  // inexact values in the shortest form that reads back as the same double.
  std::string to_string() const;
  // "n/d" in lowest terms (or "n") for exact values.
  std::string fraction() const;

 private:
  struct Big;
  // d_ >= 1: exact n_/d_ inline. d_ == 0: inexact, n_ holds the bits of the
  // double. d_ == kBig: n_ holds a Big* (16 bytes in all: numbers sit in every
  // term node and transition).
  static constexpr int64_t kBig = -1;
  static Num make_big(BigRational&& r);
  static Num add_general(const Num& a, const Num& b);
  int compare_general(const Num& o) const;
  bool identical_general(const Num& o) const;
  const Big& big() const;
  void retain() const;
  void release();
  double dbl() const {
    double v;
    __builtin_memcpy(&v, &n_, sizeof v);
    return v;
  }
  int64_t n_ = 0;
  int64_t d_ = 1;
};

// The comparison of a user's program (LANGUAGE.md §7): `=`, `\=`, `<`, `=<`,
// `>`, `>=` and btest. Under exact arithmetic it is exact; in double mode a
// and b are equal when |a - b| <= 1e-9 * max(1, |a|, |b|), so that a belief
// of 0.7 + 0.1 meets a threshold of 0.8. Neither may be NaN.
int compare_values(const Num& a, const Num& b);
// compare_values on doubles (double mode's rule), for callers holding weights.
int compare_doubles(double a, double b);
constexpr double kCompareTolerance = 1e-9;

// A weight (double, or a rational under --exact) as a Num, exactly: for bel
// in formulas and for weights that become numbers.
inline Num num_of_weight(double w) { return Num::inexact(w); }
inline Num num_of_weight(const BigRational& w) { return Num::from_rational(w); }

}  // namespace pg::support
