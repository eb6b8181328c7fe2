// The exact weight type (support::Rational) against boost's cpp_rational,
// the reference: every operation must give the same exact value, the same
// text in lowest terms and the same double, whichever form it uses.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <random>

#include "support/weight.hpp"

using pg::support::BigInt;
using pg::support::BigRational;
using pg::support::Rational;
using Form = Rational::Form;

namespace {

std::string ref_text(const BigRational& q) {
  const BigInt& n = boost::multiprecision::numerator(q);
  const BigInt& d = boost::multiprecision::denominator(q);
  return d == 1 ? n.str() : n.str() + "/" + d.str();
}

// The value, its text and its double all agree with the reference, and the
// form is the canonical one: small when numerator and denominator fit in 64
// bits, dyadic when the denominator is a power of two, big otherwise.
void same(const Rational& r, const BigRational& q) {
  INFO(ref_text(q));
  CHECK(r.to_big() == q);
  CHECK(r.text() == ref_text(q));
  CHECK(pg::support::exact_text(r) == ref_text(q));
  double rd = static_cast<double>(r), qd = static_cast<double>(q);
  CHECK(std::memcmp(&rd, &qd, sizeof rd) == 0);
  const BigInt& n = boost::multiprecision::numerator(q);
  const BigInt& d = boost::multiprecision::denominator(q);
  BigInt lim(INT64_MAX);
  Form want = (n <= lim && n >= -lim && d <= lim) ? Form::Small
              : (boost::multiprecision::msb(d) == boost::multiprecision::lsb(d)) ? Form::Dyadic
                                                                               : Form::Big;
  CHECK(r.form() == want);
  CHECK(r.is_zero() == (q == 0));
  CHECK(r.sign() == q.sign());
}

// A random operand: small fractions, powers of two, values near the 64-bit
// limits, and big values of every form.
BigRational random_value(std::mt19937_64& g) {
  std::uniform_int_distribution<int> kind(0, 7);
  std::uniform_int_distribution<int64_t> small(-1000, 1000);
  std::uniform_int_distribution<int> shift(0, 140);
  BigInt one(1);
  switch (kind(g)) {
    case 0: {
      int64_t d = small(g);
      return BigRational(BigInt(small(g))) / BigRational(BigInt(d == 0 ? 7 : d));  // (boost 1.74 refuses a negative denominator)
    }
    case 1:
      return BigRational(BigInt(small(g)), one << static_cast<unsigned>(shift(g)));
    case 2:
      return BigRational(BigInt(static_cast<int64_t>(g() >> 1)), BigInt(static_cast<int64_t>(g() >> 1) | 1));
    case 3:
      return BigRational(BigInt(INT64_MAX - static_cast<int64_t>(g() % 3)), BigInt(1 + static_cast<int64_t>(g() % 5)));
    case 4:
      return BigRational((BigInt(g()) << 70) + 1, one << static_cast<unsigned>(shift(g)));
    case 5:
      return BigRational((BigInt(g()) << 64) + g(), (BigInt(g()) << 64) + 3);
    case 6:
      return BigRational(BigInt(1), BigInt(3) * (one << 63));
    default:
      return BigRational(-small(g), 1);
  }
}

}  // namespace

TEST_CASE("weight: construction and normalisation", "[support][weight]") {
  same(Rational(), BigRational(0));
  same(Rational(6, 200), BigRational(3, 100));
  same(Rational(-6, -4), BigRational(3, 2));
  same(Rational(3, -9), BigRational(-1, 3));
  same(Rational(0, -5), BigRational(0));
  same(Rational(INT64_MAX), BigRational(INT64_MAX));
  // INT64_MIN does not fit the small form (its negation would overflow).
  same(Rational(INT64_MIN), BigRational(INT64_MIN));
  same(Rational(INT64_MIN, 2), BigRational(INT64_MIN / 2));
  same(Rational(0.375), BigRational(3, 8));
  same(Rational(0.1), BigRational(0.1));  // the double's exact value, a dyadic beyond 64 bits
  same(Rational(1e300), BigRational(1e300));
  same(Rational(5e-324), BigRational(5e-324));
  same(Rational(BigInt(1) << 200), BigRational(BigInt(1) << 200));
  same(Rational(BigRational(BigInt(10), BigInt(1) << 80)), BigRational(BigInt(5), BigInt(1) << 79));
  CHECK_THROWS(Rational(1, 0));
  same(Rational(BigInt(-6), BigInt(-4)), BigRational(3, 2));
  same(Rational(BigInt(3) << 100, BigInt(-6) << 100), BigRational(-1, 2));
  same(Rational(BigInt(1), BigInt(3) << 100), BigRational(BigInt(1), BigInt(3) << 100));
  CHECK_THROWS(Rational(BigInt(1) << 80, BigInt(0)));
}

TEST_CASE("weight: promotion past 64 bits and demotion back", "[support][weight]") {
  // 2^62 + 2^62 = 2^63 does not fit: dyadic (an integer m * 2^e).
  Rational a(int64_t(1) << 62);
  Rational s = a + a;
  same(s, BigRational(BigInt(1) << 63));
  CHECK(s.form() == Form::Dyadic);
  // Halving brings it back to the small form.
  same(s * Rational(1, 2), BigRational(BigInt(1) << 62));
  CHECK((s * Rational(1, 2)).form() == Form::Small);
  // 1/2^62 * 1/2 = 1/2^63: the denominator overflows, dyadic; times 2 small again.
  Rational t = Rational(1, int64_t(1) << 62) * Rational(1, 2);
  same(t, BigRational(BigInt(1), BigInt(1) << 63));
  same(t * Rational(2), BigRational(BigInt(1), BigInt(1) << 62));
  // A non-dyadic overflow is big: 1/(3 * 2^62) * 1/3.
  Rational u = Rational(1, 3 * (int64_t(1) << 61)) * Rational(1, 6);
  same(u, BigRational(BigInt(1), BigInt(9) * (BigInt(1) << 62)));
  CHECK(u.form() == Form::Big);
  same(u * Rational(9), BigRational(BigInt(1), BigInt(1) << 62));
  // Fair-coin weights: C(n, k) / 2^n stay dyadic, and sum to exactly 1.
  Rational total;
  for (int k = 0; k <= 200; ++k) {
    BigInt c = 1;
    for (int i = 0; i < k; ++i) c = c * (200 - i) / (i + 1);
    total += Rational(BigRational(c, BigInt(1) << 200));
  }
  same(total, BigRational(1));
  // Subtraction to zero from the dyadic form.
  Rational big = Rational(BigRational(BigInt(3), BigInt(1) << 100));
  same(big - big, BigRational(0));
  same(-big, BigRational(BigInt(-3), BigInt(1) << 100));
}

TEST_CASE("weight: comparison across forms", "[support][weight]") {
  Rational third(1, 3), half(1, 2), tiny(BigRational(BigInt(1), BigInt(1) << 100));
  Rational big(BigRational(BigInt(1), BigInt(3) << 100));
  CHECK(third < half);
  CHECK(half > third);
  CHECK(tiny < third);
  CHECK(big < tiny);
  CHECK(tiny > big);
  CHECK(tiny != big);
  CHECK(Rational(2, 4) == half);
  CHECK(half >= Rational(1, 2));
  CHECK(half <= Rational(1, 2));
  CHECK(Rational(-1, 2) < Rational(0));
  CHECK(tiny * Rational(BigInt(1) << 99) == half);
  // a/(a-1) = 1 + 1/(a-1) is below (a-1)/(a-2) = 1 + 1/(a-2): 128-bit cross products.
  CHECK_FALSE(Rational(INT64_MAX, INT64_MAX - 1) > Rational(INT64_MAX - 1, INT64_MAX - 2));
  CHECK(Rational(INT64_MAX, INT64_MAX - 1) < Rational(INT64_MAX - 1, INT64_MAX - 2));
}

TEST_CASE("weight: printing in lowest terms", "[support][weight]") {
  CHECK(Rational(10, 4).text() == "5/2");
  CHECK(Rational(-10, 4).text() == "-5/2");
  CHECK(Rational(BigRational(BigInt(6), BigInt(1) << 70)).text() == "3/590295810358705651712");  // 2^69
  CHECK(Rational(BigInt(3) << 64).text() == "55340232221128654848");
  CHECK(Rational(BigRational(BigInt(2), BigInt(3) << 70)).text() == "1/1770887431076116955136");  // 3 * 2^69
  std::ostringstream os;
  os << Rational(7, 21);
  CHECK(os.str() == "1/3");
}

TEST_CASE("weight: random arithmetic agrees with cpp_rational", "[support][weight]") {
  std::mt19937_64 g(20261215);
  for (int i = 0; i < 3000; ++i) {
    BigRational qa = random_value(g), qb = random_value(g);
    Rational a(qa), b(qb);
    same(a, qa);
    same(a + b, qa + qb);
    same(a - b, qa - qb);
    same(a * b, qa * qb);
    if (qb != 0) same(a / b, qa / qb);
    CHECK((a < b) == (qa < qb));
    CHECK((a == b) == (qa == qb));
    Rational c(a);
    c += b;
    c *= a;
    same(c, (qa + qb) * qa);
    c += c;  // aliasing
    same(c, 2 * (qa + qb) * qa);
    CHECK(pg::support::weight_hash(a) == std::hash<std::string>()(ref_text(qa)));
  }
}

TEST_CASE("weight: to_num and weight_from", "[support][weight]") {
  pg::support::Num n = pg::support::to_num(Rational(BigRational(BigInt(1), BigInt(1) << 70)));
  CHECK_FALSE(n.exact());
  CHECK(n.to_double() == std::ldexp(1.0, -70));
  CHECK(pg::support::to_num(Rational(-3, 4)).identical(pg::support::Num::ratio(-3, 4)));
  CHECK(pg::support::weight_from<Rational>(pg::support::Num::ratio(9, 10)) == Rational(9, 10));
  CHECK(pg::support::weight_from<Rational>(pg::support::Num::inexact(0.25)) == Rational(1, 4));
}

TEST_CASE("weight: add_product agrees with a += b * c", "[support][weight]") {
  std::mt19937_64 g(7);
  BigInt one(1);
  // Dyadic sums of dyadic weights times +-1/2^k (the fast path), and any
  // other operands (the general one), including a sum that starts at zero
  // and a large integer halved back into the small form.
  std::vector<std::pair<BigRational, BigRational>> cases = {
      {BigRational(one << 63), BigRational(1, 2)},
      {BigRational(one << 64), BigRational(-1, 4)},
  };
  for (int i = 0; i < 500; ++i) {
    BigRational a((BigInt(g()) << 64) + (g() | 1), one << static_cast<unsigned>(g() % 200));
    int64_t k = int64_t(1) << (g() % 62);
    cases.push_back({a, BigRational(BigInt((g() & 1) ? 1 : -1), BigInt(k))});
    cases.push_back({a, random_value(g)});
  }
  BigRational qacc = 0;
  Rational acc;
  for (auto& [qa, qb] : cases) {
    Rational zero;
    zero.add_product(Rational(qa), Rational(qb));
    same(zero, qa * qb);
    acc.add_product(Rational(qa), Rational(qb));
    qacc += qa * qb;
    same(acc, qacc);
  }
  double d = 0.1;
  pg::support::add_product(d, 0.2, 0.3);
  CHECK(d == 0.1 + 0.2 * 0.3);
}
