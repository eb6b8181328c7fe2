// Unit tests of support/: exact numbers, formatting, weights, diagnostics.
#include <catch2/catch.hpp>

#include <cstdint>
#include <limits>
#include <string>

#include "support/diagnostics.hpp"
#include "support/format.hpp"
#include "support/num.hpp"
#include "support/source.hpp"
#include "support/weight.hpp"

using pg::support::Num;
using pg::support::Rational;

// ------------------------------------------------------------------ Num

TEST_CASE("num: decimal literals parse exactly", "[support][num]") {
  // 0.95 = 95/100 = 19/20 in lowest terms.
  auto a = Num::parse("0.95");
  REQUIRE(a);
  CHECK(a->exact());
  CHECK(a->num() == 19);
  CHECK(a->den() == 20);
  CHECK(*a == Num::ratio(19, 20));
  CHECK(a->identical(Num::ratio(19, 20)));

  // 1e-3 = 1/1000.
  auto b = Num::parse("1e-3");
  REQUIRE(b);
  CHECK(b->exact());
  CHECK(b->num() == 1);
  CHECK(b->den() == 1000);

  // 2.5E+4 = 25/10 * 10^4 = 25000.
  auto c = Num::parse("2.5E+4");
  REQUIRE(c);
  CHECK(c->exact());
  CHECK(c->is_integer());
  CHECK(c->num() == 25000);
  CHECK(c->den() == 1);

  // 10 is the integer 10.
  auto d = Num::parse("10");
  REQUIRE(d);
  CHECK(d->identical(Num(10)));

  // 0.30 = 3/10 (trailing zeros do not matter).
  auto e = Num::parse("0.30");
  REQUIRE(e);
  CHECK(e->identical(Num::ratio(3, 10)));
}

TEST_CASE("num: malformed literals are rejected", "[support][num]") {
  CHECK_FALSE(Num::parse(""));
  CHECK_FALSE(Num::parse("abc"));
  CHECK_FALSE(Num::parse("1e"));
  CHECK_FALSE(Num::parse("1.5x"));
}

TEST_CASE("num: arithmetic and comparison are exact", "[support][num]") {
  Num a = *Num::parse("0.1"), b = *Num::parse("0.2"), c = *Num::parse("0.3");
  // 1/10 + 2/10 = 3/10 exactly (unlike doubles).
  Num s = a + b;
  CHECK(s.exact());
  CHECK(s == c);
  CHECK(s.identical(c));
  // 1/3 * 3 = 1.
  Num third = Num::ratio(1, 3);
  CHECK((third * Num(3)).identical(Num(1)));
  // 1/3 + 1/6 = 1/2.
  CHECK((third + Num::ratio(1, 6)).identical(Num::ratio(1, 2)));
  // 1 - 0.95 = 1/20.
  CHECK((Num(1) - *Num::parse("0.95")).identical(Num::ratio(1, 20)));
  // (7/10) / (73/100) = 70/73.
  CHECK((Num::ratio(7, 10) / Num::ratio(73, 100)).identical(Num::ratio(70, 73)));
  // -(2/5) = -2/5; lowest terms with negative denominator.
  CHECK((-Num::ratio(2, 5)).identical(Num::ratio(-2, 5)));
  CHECK(Num::ratio(2, -4).identical(Num::ratio(-1, 2)));
  CHECK(Num::ratio(0, 7).identical(Num(0)));
  // Comparison: 1/3 < 0.3334 and 1/3 > 0.3333, exactly.
  CHECK(third < *Num::parse("0.3334"));
  CHECK(third > *Num::parse("0.3333"));
  CHECK(Num::ratio(2, 6) == third);
  CHECK(third.compare(Num::ratio(1, 3)) == 0);
  CHECK(Num::ratio(-1, 2).sign() == -1);
  CHECK(Num(0).sign() == 0);
  CHECK(Num(0).is_zero());
}

TEST_CASE("num: overflow falls back to an inexact value", "[support][num]") {
  const int64_t big = std::numeric_limits<int64_t>::max();
  // INT64_MAX * 2 does not fit in 64 bits: inexact, about 1.8447e19.
  Num p = Num(big) * Num(2);
  CHECK_FALSE(p.exact());
  CHECK(p.to_double() == Approx(2.0 * static_cast<double>(big)));
  // INT64_MAX + 1 overflows too.
  Num s = Num(big) + Num(1);
  CHECK_FALSE(s.exact());
  CHECK(s.to_double() == Approx(9.223372036854775808e18));
  // A fraction whose denominator overflows: 1/(2^40) * 1/(2^40) = 2^-80.
  Num tiny = Num::ratio(1, int64_t(1) << 40) * Num::ratio(1, int64_t(1) << 40);
  CHECK_FALSE(tiny.exact());
  CHECK(tiny.to_double() == Approx(8.271806125530277e-25));
  // Inexact arithmetic stays inexact; comparisons still work.
  CHECK_FALSE((s + Num(1)).exact());
  CHECK(s > Num(big / 2));
  // Inexact vs exact identity: 0.5 (double) is equal to 1/2 but not identical.
  Num half_d = Num::inexact(0.5);
  CHECK(half_d == Num::ratio(1, 2));
  CHECK_FALSE(half_d.identical(Num::ratio(1, 2)));
  // Literals are exact however many digits they have (in every mode).
  auto huge = Num::parse("123456789012345678901234567890123456789");
  REQUIRE(huge);
  CHECK(huge->exact());
  CHECK(huge->fraction() == "123456789012345678901234567890123456789");
  CHECK(huge->to_double() == Approx(1.2345678901234568e38));
}

TEST_CASE("num: to_string gives the source form", "[support][num]") {
  CHECK(Num::ratio(19, 20).to_string() == "0.95");
  CHECK(Num::ratio(1, 3).to_string() == "1/3");
  CHECK(Num(10).to_string() == "10");
  CHECK(Num::ratio(-5, 2).to_string() == "-2.5");
  CHECK(Num::ratio(3, 100).to_string() == "0.03");
  CHECK(Num::ratio(1, 1000).to_string() == "0.001");
  CHECK(Num::ratio(-1, 20).to_string() == "-0.05");
  CHECK(Num(0).to_string() == "0");
  CHECK(Num(-7).to_string() == "-7");
  CHECK(Num::ratio(70, 73).to_string() == "70/73");
  CHECK(Num::inexact(0.5).to_string() == "0.5");
  CHECK(Num::inexact(0.1).to_string() == "0.1");
}

TEST_CASE("num: fraction gives n/d in lowest terms", "[support][num]") {
  CHECK(Num::ratio(19, 20).fraction() == "19/20");
  CHECK(Num::ratio(6, 8).fraction() == "3/4");
  CHECK(Num(10).fraction() == "10");
  CHECK(Num::ratio(-1, 3).fraction() == "-1/3");
  CHECK(Num::parse("0.03")->fraction() == "3/100");
}

// ------------------------------------------------------------------ format

TEST_CASE("format: fmt_num prints 6 significant digits without trailing zeros", "[support][format]") {
  CHECK(pg::support::fmt_num(0.03) == "0.03");
  CHECK(pg::support::fmt_num(0.3 * 0.1) == "0.03");
  // 70/73 = 0.95890410958... → 6 significant digits 0.958904.
  CHECK(pg::support::fmt_num(70.0 / 73.0) == "0.958904");
  CHECK(pg::support::fmt_num(20) == "20");
  CHECK(pg::support::fmt_num(20.0) == "20");
  CHECK(pg::support::fmt_num(1e-5) == "1e-05");
  CHECK(pg::support::fmt_num(0) == "0");
  CHECK(pg::support::fmt_num(1) == "1");
  CHECK(pg::support::fmt_num(0.95) == "0.95");
  CHECK(pg::support::fmt_num(-2.5) == "-2.5");
}

// ------------------------------------------------------------------ weight

TEST_CASE("weight: exact_text and to_num", "[support][weight]") {
  CHECK(pg::support::exact_text(Rational(3, 100)) == "3/100");
  CHECK(pg::support::exact_text(Rational(6, 200)) == "3/100");
  CHECK(pg::support::exact_text(Rational(1)) == "1");
  CHECK(pg::support::exact_text(Rational(0)) == "0");
  CHECK(pg::support::exact_text(Rational(70, 73)) == "70/73");
  CHECK(pg::support::exact_text(0.5) == "0.5");

  // weight_from: a Num 0.95 becomes the rational 19/20.
  Rational w = pg::support::weight_from<Rational>(*Num::parse("0.95"));
  CHECK(w == Rational(19, 20));
  CHECK(pg::support::weight_from<double>(Num::ratio(1, 4)) == 0.25);

  // to_num of a rational that fits is exact.
  Num n = pg::support::to_num(Rational(3, 100));
  CHECK(n.exact());
  CHECK(n.identical(Num::ratio(3, 100)));
  // to_num of a double is inexact.
  Num d = pg::support::to_num(0.25);
  CHECK_FALSE(d.exact());
  CHECK(d == Num::ratio(1, 4));
  // A rational with a denominator beyond 64 bits: inexact, about 10^-30.
  Rational tiny = Rational(1) / Rational(boost::multiprecision::cpp_int("1000000000000000000000000000000"));
  Num t = pg::support::to_num(tiny);
  CHECK_FALSE(t.exact());
  CHECK(t.to_double() == Approx(1e-30));
  CHECK(pg::support::is_zero(Rational(0)));
  CHECK_FALSE(pg::support::is_zero(tiny));
}

// ------------------------------------------------------------------ diagnostics

TEST_CASE("diagnostics: render in GNU format with source line and caret", "[support][diagnostics]") {
  using namespace pg::support;
  uint32_t id = sources().add("diag.pg", "", "fluent(x).\nproc(main, [foo, bar]).\n");
  Diagnostic d{Severity::Error, Loc{id, 2, 13, 3}, "undefined procedure 'foo/0'"};
  // Column 13 of "proc(main, [foo, bar])." is the 'f' of foo (12 characters before it);
  // the caret line repeats 12 spaces, then ^ and len-1 = 2 tildes.
  std::string expected =
      "diag.pg:2:13: error: undefined procedure 'foo/0'\n"
      "  proc(main, [foo, bar]).\n"
      "  " + std::string(12, ' ') + "^~~\n";
  CHECK(render(d, false) == expected);

  Diagnostic w{Severity::Warning, Loc{id, 1, 1, 1}, "unused"};
  CHECK(render(w, false) == "diag.pg:1:1: warning: unused\n  fluent(x).\n  ^\n");
  Diagnostic nt{Severity::Note, Loc{id, 1, 8, 1}, "here"};
  CHECK(render(nt, false) == "diag.pg:1:8: note: here\n  fluent(x).\n         ^\n");

  // No location: "pgolog: error: msg".
  Diagnostic nl{Severity::Error, Loc{}, "no input"};
  CHECK(render(nl, false) == "pgolog: error: no input\n");
}

TEST_CASE("diagnostics: caret under the right column with a tab in the line", "[support][diagnostics]") {
  using namespace pg::support;
  uint32_t id = sources().add("tab.pg", "", "\tfoo(bar).\n");
  // Column 6 (bytes): '\t'=1 f=2 o=3 o=4 (=5 b=6. The caret line keeps the tab
  // (so it lines up in a terminal) and pads the other 4 columns with spaces.
  Diagnostic d{Severity::Error, Loc{id, 1, 6, 3}, "unknown constant 'bar'"};
  CHECK(render(d, false) == "tab.pg:1:6: error: unknown constant 'bar'\n  \tfoo(bar).\n  \t    ^~~\n");
  // A length running past the end of the line is clipped: col 9 ')' and '.' remain (2 chars).
  Diagnostic e{Severity::Error, Loc{id, 1, 9, 50}, "x"};
  CHECK(render(e, false) == "tab.pg:1:9: error: x\n  \tfoo(bar).\n  \t       ^~\n");
}

TEST_CASE("diagnostics: sort by position, stable, duplicates removed", "[support][diagnostics]") {
  using namespace pg::support;
  uint32_t id = sources().add("sort.pg", "", "a.\nb.\nc.\n");
  Diagnostics ds;
  ds.error(Loc{id, 3, 1, 1}, "third");
  ds.warning(Loc{id, 1, 1, 1}, "first-w");
  ds.error(Loc{id, 2, 1, 1}, "second");
  ds.error(Loc{id, 1, 1, 1}, "first-e");  // same position as first-w: keeps insertion order
  ds.error(Loc{id, 2, 1, 1}, "second");   // exact duplicate
  ds.error(Loc{id, 2, 1, 1}, "second");   // exact duplicate
  CHECK(ds.error_count() == 5);
  ds.sort();
  REQUIRE(ds.all().size() == 4);
  CHECK(ds.all()[0].message == "first-w");
  CHECK(ds.all()[1].message == "first-e");
  CHECK(ds.all()[2].message == "second");
  CHECK(ds.all()[3].message == "third");
  // Error count recomputed: first-e, second, third.
  CHECK(ds.error_count() == 3);
  CHECK(ds.has_errors());
  // render_all concatenates in order.
  std::string all = render_all(ds, false);
  CHECK(all.find("sort.pg:1:1: warning: first-w") < all.find("sort.pg:1:1: error: first-e"));
  CHECK(all.find("sort.pg:1:1: error: first-e") < all.find("sort.pg:2:1: error: second"));
  CHECK(all.find("sort.pg:2:1: error: second") < all.find("sort.pg:3:1: error: third"));
  ds.clear();
  CHECK_FALSE(ds.has_errors());
  CHECK(ds.all().empty());
}
