#include "support/weight.hpp"

#include <functional>

namespace pg::support {

std::string exact_text(const Rational& w) {
  auto n = boost::multiprecision::numerator(w);
  auto d = boost::multiprecision::denominator(w);
  if (d == 1) return n.str();
  return n.str() + "/" + d.str();
}

std::string exact_text(double w) { return Num::inexact(w).to_string(); }

Num to_num(double w) { return Num::inexact(w); }

Num to_num(const Rational& w) {
  auto n = boost::multiprecision::numerator(w);
  auto d = boost::multiprecision::denominator(w);
  using boost::multiprecision::cpp_int;
  static const cpp_int lim = cpp_int(INT64_MAX);
  if (n <= lim && n >= -lim && d <= lim) return Num::ratio(static_cast<int64_t>(n), static_cast<int64_t>(d));
  return Num::inexact(static_cast<double>(w));
}

size_t weight_hash(const Rational& w) {
  return std::hash<std::string>()(exact_text(w));
}

}  // namespace pg::support
