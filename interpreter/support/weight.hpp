// Weights: probabilities and belief weights, `double` or exact rationals
// (--exact). One set of operations for both so the engines are templates.
#pragma once
#include <boost/multiprecision/cpp_int.hpp>
#include <string>

#include "support/num.hpp"

namespace pg::support {

using Rational = boost::multiprecision::cpp_rational;

template <class W>
W weight_from(const Num& n);

template <>
inline double weight_from<double>(const Num& n) {
  return n.to_double();
}

template <>
inline Rational weight_from<Rational>(const Num& n) {
  if (n.exact()) return Rational(n.num()) / Rational(n.den());
  return Rational(n.to_double());
}

inline double to_double(double w) { return w; }
inline double to_double(const Rational& w) { return static_cast<double>(w); }

inline bool is_zero(double w) { return w == 0.0; }
inline bool is_zero(const Rational& w) { return w == 0; }

// Exact text: "3/100", "1", "0" (doubles print with the shortest round-trip form).
std::string exact_text(const Rational& w);
std::string exact_text(double w);

// A weight as a Num (for bel in formulas): exact when it fits.
Num to_num(double w);
Num to_num(const Rational& w);

inline size_t weight_hash(double w) { return std::hash<double>()(w); }
size_t weight_hash(const Rational& w);

}  // namespace pg::support
