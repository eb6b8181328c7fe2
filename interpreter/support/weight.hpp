// Weights: probabilities and belief weights, `double` or exact rationals
// (--exact). One set of operations for both so the engines are templates.
//
// The exact weight `Rational` keeps a value in the cheapest of three forms:
// 64-bit numerator and denominator in lowest terms (most probabilities:
// 3/10, 1/2^k); a dyadic m * 2^e with an unbounded odd mantissa (the weights
// of fair-coin runs, whose denominators outgrow 64 bits, added and
// multiplied with shifts and no gcd); and an unbounded cpp_rational for
// everything else. The form is canonical (the first that holds the value),
// so equal values have equal representations. Results are the exact
// rationals that cpp_rational gives; only the cost differs.
#pragma once
#include <boost/multiprecision/cpp_int.hpp>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <type_traits>

#include "support/num.hpp"

namespace pg::support {

using BigInt = boost::multiprecision::cpp_int;
using BigRational = boost::multiprecision::cpp_rational;
__extension__ typedef __int128 Int128;
__extension__ typedef unsigned __int128 UInt128;

class Rational {
 public:
  Rational() = default;
  template <class I, std::enable_if_t<std::is_integral_v<I>, int> = 0>
  Rational(I n) {  // NOLINT: implicit from integers, like cpp_rational
    set_ratio(static_cast<Int128>(n), 1);
  }
  // n/d (d != 0), reduced.
  template <class I, class J, std::enable_if_t<std::is_integral_v<I> && std::is_integral_v<J>, int> = 0>
  Rational(I n, J d) {
    set_ratio(static_cast<Int128>(n), static_cast<Int128>(d));
  }
  // The exact value of a finite double.
  explicit Rational(double v);
  explicit Rational(const BigInt& n) { set(BigRational(n)); }
  // n/d (d != 0), reduced.
  Rational(const BigInt& n, const BigInt& d);
  explicit Rational(const BigRational& q) { set(q); }
  Rational(const Rational& o) { copy_from(o); }
  Rational(Rational&& o) noexcept : n_(o.n_), d_(o.d_) {
    o.n_ = 0;
    o.d_ = 1;
  }
  Rational& operator=(const Rational& o) {
    if (this != &o) {
      Rational t(o);
      swap(t);
    }
    return *this;
  }
  Rational& operator=(Rational&& o) noexcept {
    swap(o);
    return *this;
  }
  ~Rational() { drop(); }
  void swap(Rational& o) noexcept {
    std::swap(n_, o.n_);
    std::swap(d_, o.d_);
  }

  // The form in use (for tests and statistics).
  enum class Form { Small, Dyadic, Big };
  Form form() const;
  bool is_zero() const { return d_ == 1 && n_ == 0; }
  int sign() const;

  BigRational to_big() const;
  explicit operator double() const;
  // Lowest terms: "3/100", "1", "0", "-1/2".
  std::string text() const;

  Rational& operator+=(const Rational& o);
  Rational& operator-=(const Rational& o);
  Rational& operator*=(const Rational& o);
  Rational& operator/=(const Rational& o);  // o != 0
  Rational operator-() const;
  // *this += a * b, without the temporary when it can.
  void add_product(const Rational& a, const Rational& b);
  friend Rational operator+(Rational a, const Rational& b) { return a += b; }
  friend Rational operator-(Rational a, const Rational& b) { return a -= b; }
  friend Rational operator*(Rational a, const Rational& b) { return a *= b; }
  friend Rational operator/(Rational a, const Rational& b) { return a /= b; }

  friend bool operator==(const Rational& a, const Rational& b) { return a.equal(b); }
  friend bool operator!=(const Rational& a, const Rational& b) { return !a.equal(b); }
  friend bool operator<(const Rational& a, const Rational& b) { return a.compare(b) < 0; }
  friend bool operator>(const Rational& a, const Rational& b) { return a.compare(b) > 0; }
  friend bool operator<=(const Rational& a, const Rational& b) { return a.compare(b) <= 0; }
  friend bool operator>=(const Rational& a, const Rational& b) { return a.compare(b) >= 0; }
  int compare(const Rational& o) const;

  // The 64-bit numerator and denominator of a value in the small form.
  int64_t small_num() const { return n_; }
  int64_t small_den() const { return d_; }

 private:
  struct Heap;
  // d_ >= 1: the small form n_/d_ (lowest terms, n_ != INT64_MIN).
  // d_ == 0: n_ holds a Heap* (dyadic or big).
  int64_t n_ = 0;
  int64_t d_ = 1;

  bool small() const { return d_ != 0; }
  Heap* heap() const { return reinterpret_cast<Heap*>(n_); }
  void drop() noexcept;
  void copy_from(const Rational& o);
  bool equal(const Rational& o) const;
  // Sets the canonical form of n/d (d != 0; |n|, |d| < 2^127).
  void set_ratio(Int128 n, Int128 d);
  void set(const BigRational& q);
  // m * 2^e (any m).
  void set_dyadic(BigInt m, int64_t e);
  // Whether the value is m * 2^e; fills them (m odd unless 0).
  bool as_dyadic(BigInt& m, int64_t& e) const;
  void set_heap(Heap* h);
};

std::ostream& operator<<(std::ostream& os, const Rational& r);

template <class W>
W weight_from(const Num& n);

template <>
inline double weight_from<double>(const Num& n) {
  return n.to_double();
}

template <>
inline Rational weight_from<Rational>(const Num& n) {
  if (n.exact()) return Rational(n.num(), n.den());
  return Rational(n.to_double());
}

inline double to_double(double w) { return w; }
inline double to_double(const Rational& w) { return static_cast<double>(w); }

// acc += a * b (for doubles exactly that expression: a * b rounded, then added).
inline void add_product(double& acc, double a, double b) { acc += a * b; }
inline void add_product(Rational& acc, const Rational& a, const Rational& b) { acc.add_product(a, b); }

inline bool is_zero(double w) { return w == 0.0; }
inline bool is_zero(const Rational& w) { return w.is_zero(); }

// Exact text: "3/100", "1", "0" (doubles print with the shortest round-trip form).
std::string exact_text(const Rational& w);
std::string exact_text(double w);

// A weight as a Num (for bel in formulas): exact when it fits.
Num to_num(double w);
Num to_num(const Rational& w);

// A weight as a Num, exactly (num.hpp has the double and cpp_rational ones).
inline Num num_of_weight(const Rational& w) {
  if (w.form() == Rational::Form::Small) return Num::ratio(w.small_num(), w.small_den());
  return Num::from_rational(w.to_big());
}

inline size_t weight_hash(double w) { return std::hash<double>()(w); }
size_t weight_hash(const Rational& w);

}  // namespace pg::support
