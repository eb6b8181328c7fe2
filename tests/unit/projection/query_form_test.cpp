// Unit tests of projection/query_form: the forms of a query (dist, given)
// and the canonical order of dist values.
#include <catch2/catch.hpp>

#include <algorithm>

#include "../support/test_helpers.hpp"
#include "projection/query_form.hpp"

using namespace pg;
using pg::projection::DistValue;
using pg::projection::QueryKind;
using pg::support::Num;
using pgtest::term;
using pgtest::World;

TEST_CASE("query_form: plain, dist, given and nested given", "[projection][query]") {
  World w("fluent(f). fluent(g). fluent(x, number). proc(main, nil).");
  REQUIRE(w.ok());
  auto p = projection::query_form(w.d, term("f & g"));
  CHECK(p.kind == QueryKind::Probability);
  CHECK(p.cond == nullptr);
  CHECK(projection::query_form(w.d, term("x + 1")).kind == QueryKind::Expectation);
  CHECK(projection::query_form(w.d, term("f")).kind == QueryKind::Probability);  // a boolean fluent
  auto d = projection::query_form(w.d, term("dist(x)"));
  CHECK(d.kind == QueryKind::Distribution);
  CHECK(d.expr == term("x"));
  auto g = projection::query_form(w.d, term("given(x, f)"));
  CHECK(g.kind == QueryKind::Expectation);
  CHECK(g.expr == term("x"));
  CHECK(g.cond == term("f"));
  auto gd = projection::query_form(w.d, term("given(dist(x), f)"));
  CHECK(gd.kind == QueryKind::Distribution);
  CHECK(gd.cond == term("f"));
  // given(given(Q, G1), G2) conditions on G1 & G2.
  auto gg = projection::query_form(w.d, term("given(given(f, g), x > 1)"));
  CHECK(gg.kind == QueryKind::Probability);
  CHECK(gg.cond == term("g & (x > 1)"));
}

TEST_CASE("dist values: numbers ascending first, then by text", "[projection][query]") {
  auto num = [](Num n) {
    DistValue v;
    v.is_num = true;
    v.num = n;
    v.text = n.to_string();
    return v;
  };
  auto txt = [](const std::string& s) {
    DistValue v;
    v.text = s;
    return v;
  };
  std::vector<DistValue> vs{txt("true"), num(Num(10)), txt("false"), num(Num::ratio(1, 2)), txt("b"), num(Num(-3))};
  std::sort(vs.begin(), vs.end(), projection::dist_less);
  std::vector<std::string> order;
  for (auto& v : vs) order.push_back(v.text);
  CHECK(order == std::vector<std::string>{"-3", "0.5", "10", "b", "false", "true"});
  CHECK(projection::dist_same(num(Num(2)), num(Num::inexact(2.0))));
  CHECK_FALSE(projection::dist_same(num(Num(2)), txt("2")));
}
