// Unit tests of Num beyond 64 bits (--exact), literal ranges, and the
// comparison of LANGUAGE.md §7. Expected fractions were computed with Python's
// fractions module (the command is given with each value).
#include <catch2/catch.hpp>

#include <cstdint>
#include <limits>
#include <string>

#include "support/num.hpp"

using pg::support::BigRational;
using pg::support::compare_values;
using pg::support::Num;

namespace {
// Sets exact arithmetic for one test and restores double mode after it.
struct ExactMode {
  explicit ExactMode(bool on) { pg::support::set_exact_arithmetic(on); }
  ~ExactMode() { pg::support::set_exact_arithmetic(false); }
};
}  // namespace

TEST_CASE("num: exact arithmetic promotes to unbounded rationals on overflow", "[support][num]") {
  ExactMode m(true);
  const int64_t big = std::numeric_limits<int64_t>::max();
  // python3 -c "print((2**63-1)*2)" -> 18446744073709551614
  Num p = Num(big) * Num(2);
  CHECK(p.exact());
  CHECK_FALSE(p.small());
  CHECK(p.fraction() == "18446744073709551614");
  CHECK(p.is_integer());
  CHECK_FALSE(p.as_int64());
  // Back into 64 bits: (2^64 - 2) / 2 = INT64_MAX, held inline again.
  Num q = p / Num(2);
  CHECK(q.small());
  CHECK(q.identical(Num(big)));
  // 2^-80: python3 -c "from fractions import Fraction as F; print(F(1,2**80))"
  Num tiny = Num::ratio(1, int64_t(1) << 40) * Num::ratio(1, int64_t(1) << 40);
  CHECK(tiny.exact());
  CHECK(tiny.fraction() == "1/1208925819614629174706176");
  CHECK(tiny.to_double() == Approx(8.271806125530277e-25));
  // 0.9^20: python3 -c "from fractions import Fraction as F; print(F(9,10)**20)"
  Num x(1);
  for (int i = 0; i < 20; ++i) x = x * *Num::parse("0.9");
  CHECK(x.fraction() == "12157665459056928801/100000000000000000000");
  // 20 decimals: printed as the fraction (decimals only up to 18 digits).
  CHECK(x.to_string() == "12157665459056928801/100000000000000000000");
  // 3^50: python3 -c "print(3**50)"
  Num y(1);
  for (int i = 0; i < 50; ++i) y = y * Num(3);
  CHECK(y.to_string() == "717897987691852588770249");
  CHECK(y.to_double() == Approx(7.178979876918526e23));
  // Exact comparison and subtraction of big values: 3^50 - (3^50 - 1) = 1.
  Num y1 = y - Num(1);
  CHECK(y1 < y);
  CHECK((y - y1).identical(Num(1)));
  CHECK((-y).sign() == -1);
  CHECK((-y).to_string() == "-717897987691852588770249");
  // A big terminating decimal with few decimals prints as a decimal: 3^50 + 1/4.
  CHECK((y + Num::ratio(1, 4)).to_string() == "717897987691852588770249.25");
  // 0.9^1000 converts to a double correctly (about 1.7478e-46), not NaN.
  Num z(1);
  for (int i = 0; i < 1000; ++i) z = z * *Num::parse("0.9");
  CHECK(z.to_double() == Approx(1.747871251722651e-46));
}

TEST_CASE("num: double mode still falls back to doubles on overflow", "[support][num]") {
  ExactMode m(false);
  Num p = Num(std::numeric_limits<int64_t>::max()) * Num(2);
  CHECK_FALSE(p.exact());
  // A big literal in double mode: exact as read, its arithmetic in double.
  Num h = *Num::parse("123456789012345678901234567890");
  CHECK(h.exact());
  CHECK_FALSE((h * Num(2)).exact());
  CHECK((h * Num(2)).to_double() == Approx(2.4691357802469136e29));
}

TEST_CASE("num: big values are shared, identical and hashed by value", "[support][num]") {
  ExactMode m(true);
  Num a = *Num::parse("123456789012345678901234567890");
  Num b = Num(1234567890123456789LL) * Num(100000000000LL) + Num(1234567890LL);
  // 1234567890123456789 * 10^11 + 1234567890 = 123456789012345678900000000000 + 1234567890
  CHECK(b.fraction() == "123456789012345678901234567890");
  CHECK(a.identical(b));
  CHECK(a.hash() == b.hash());
  CHECK_FALSE(a.identical(Num(1)));
  Num c = a;  // copies share the value
  Num d = std::move(c);
  CHECK(d.identical(a));
  c = d;
  d = Num(3);
  CHECK(c.identical(a));
  CHECK(d.identical(Num(3)));
  // from_rational is inline when the value fits.
  CHECK(Num::from_rational(BigRational(3, 100)).small());
  CHECK(Num::from_rational(BigRational(3, 100)).identical(Num::ratio(3, 100)));
  CHECK(a.rational() == BigRational(pg::support::BigInt("123456789012345678901234567890")));
}

TEST_CASE("num: literals are exact or a range error", "[support][num]") {
  // python3 -c "from fractions import Fraction as F; print(F('0.1234567890123456789012345678901234567890'))"
  auto a = Num::parse("0.1234567890123456789012345678901234567890");
  REQUIRE(a);
  CHECK(a->fraction() == "123456789012345678901234567890123456789/1000000000000000000000000000000000000000");
  // 1e-30 exactly: 1/10^30.
  auto b = Num::parse("1e-30");
  REQUIRE(b);
  CHECK(b->fraction() == "1/1000000000000000000000000000000");
  // 1.5e300 = 15 * 10^299, an integer of 301 digits.
  auto c = Num::parse("1.5e300");
  REQUIRE(c);
  CHECK(c->is_integer());
  CHECK(c->fraction() == "15" + std::string(299, '0'));
  std::string why;
  CHECK_FALSE(Num::parse("1e400", &why));
  CHECK(why == "is out of range: larger than the largest double (about 1.8e308)");
  CHECK_FALSE(Num::parse("1e-400", &why));
  CHECK(why == "is out of range: not 0, but smaller than the smallest double (about 4.9e-324)");
  // A denormal is a double: accepted, exact 1/10^310.
  auto dn = Num::parse("1e-310");
  REQUIRE(dn);
  CHECK(dn->fraction() == "1/1" + std::string(310, '0'));
  // Zero in any spelling is zero, not an underflow.
  CHECK(Num::parse("0.000e-999")->is_zero());
  // An exponent too large for any integer type is a range error, not UB.
  CHECK_FALSE(Num::parse("1e99999999999999999999", &why));
  CHECK(why.rfind("is out of range", 0) == 0);
  // 40 digits used to overflow the parser's 128-bit accumulator (UB).
  auto forty = Num::parse(std::string(40, '9'));
  REQUIRE(forty);
  CHECK(forty->fraction() == std::string(40, '9'));
  auto forty_frac = Num::parse("0." + std::string(40, '9'));
  REQUIRE(forty_frac);
  CHECK(forty_frac->fraction() == std::string(40, '9') + "/1" + std::string(40, '0'));
  // Longer than kMaxLiteral characters: an error.
  CHECK(Num::parse("0." + std::string(998, '1')));  // 1000 characters, in range
  CHECK_FALSE(Num::parse(std::string(1001, '1'), &why));
  CHECK(why == "has 1001 characters, more than the 1000 a number may have");
  CHECK_FALSE(Num::parse("1.2.3", &why));
  CHECK(why == "is malformed");
}

TEST_CASE("num: compare_values has the tolerance of §7 in double mode only", "[support][num]") {
  Num a = Num::inexact(0.7 + 0.1), b = *Num::parse("0.8");
  Num c = Num::inexact(0.1 + 0.2), d = *Num::parse("0.3");
  REQUIRE(0.7 + 0.1 != 0.8);  // 0.7999999999999999
  REQUIRE(0.1 + 0.2 != 0.3);  // 0.30000000000000004
  {
    ExactMode m(false);
    CHECK(compare_values(a, b) == 0);
    CHECK(compare_values(c, d) == 0);
    // 1e-9 * max(1, |a|, |b|): 1 and 1 + 1e-10 are equal, 1 and 1 + 1e-8 are not.
    CHECK(compare_values(Num(1), Num::inexact(1 + 1e-10)) == 0);
    CHECK(compare_values(Num(1), Num::inexact(1 + 1e-8)) < 0);
    CHECK(compare_values(Num::inexact(1 + 1e-8), Num(1)) > 0);
    // Relative for large values: 1e12 and 1e12 + 100 differ by 1e-10 relative.
    CHECK(compare_values(Num(1000000000000), Num(1000000000100)) == 0);
    CHECK(compare_values(Num(1000000000000), Num(1000000100000)) < 0);
    // Absolute below 1: 1e-12 equals 0.
    CHECK(compare_values(Num::inexact(1e-12), Num(0)) == 0);
    CHECK(compare_values(Num::inexact(std::numeric_limits<double>::infinity()), Num(5)) > 0);
    CHECK(compare_values(Num::inexact(std::numeric_limits<double>::infinity()),
                         Num::inexact(std::numeric_limits<double>::infinity())) == 0);
  }
  {
    ExactMode m(true);
    // Exact arithmetic compares exactly.
    CHECK(compare_values(Num::ratio(1, 3), Num::ratio(1, 3) + *Num::parse("1e-15")) < 0);
    CHECK(compare_values(*Num::parse("0.7") + *Num::parse("0.1"), b) == 0);
  }
}
