// Unit tests of domain/params: parameter values replace their atoms at
// load time; the closest-name suggestion is tested with support/suggest.
#include "ast/occurrence.hpp"
#include <catch2/catch.hpp>

#include "../support/test_helpers.hpp"
#include "domain/params.hpp"

using namespace pg;
using pgtest::term;
using pgtest::World;

TEST_CASE("param: the atom stands for its value, also before the declaration", "[domain][params]") {
  World w("fluent(x, number). proc(main, [assign(x, rate * 2), prob(rate, nil)]). param(rate, 0.25). "
          "query(q, x = rate).");
  REQUIRE(w.ok());
  CHECK(w.body("main") == term("[assign(x, 0.25 * 2), prob(0.25, nil)]"));
  REQUIRE(w.d.queries.size() == 1);
  CHECK(w.d.queries[0].expr == term("x = 0.25"));
  REQUIRE(w.d.params.count("rate"));
  CHECK(domain::param_text(w.d.params.at("rate").value) == "0.25");
}

TEST_CASE("param: declaration names and quoted atoms are not replaced", "[domain][params]") {
  World w("param(mode, fast). action(setMode(M)). proc(main, [setMode(mode), setMode('mode')]).");
  REQUIRE(w.ok());
  CHECK(w.body("main") == term("[setMode(fast), setMode(mode)]"));
}

TEST_CASE("param: an override replaces the default", "[domain][params]") {
  pg::domain::Domain d;
  pg::support::Diagnostics diags;
  uint32_t id = pg::support::sources().add("<set>", "", "0.5");
  pg::syntax::SynTerm v;
  REQUIRE(pg::syntax::parse_term(id, v, diags));
  d.param_overrides["rate"] = v;
  pg::domain::load_stdlib(d, diags);
  pg::domain::load_text(d, "t.pg", "param(rate, 0.25). proc(main, prob(rate, nil)).", diags, {});
  REQUIRE_FALSE(diags.has_errors());
  CHECK(pg::ast::relocate(d.proc(pg::ast::sym("main"), 0)->body, 0) == term("prob(0.5, nil)"));
  CHECK(d.params.at("rate").overridden);
}

TEST_CASE("param_is_number: numbers and arithmetic on them", "[domain][params]") {
  auto syn = [](const std::string& text) {
    pg::support::Diagnostics diags;
    uint32_t id = pg::support::sources().add("t.pg", "", text);
    pg::syntax::SynTerm st;
    REQUIRE(pg::syntax::parse_term(id, st, diags));
    return st;
  };
  CHECK(domain::param_is_number(syn("0.9")));
  CHECK(domain::param_is_number(syn("-2")));
  CHECK(domain::param_is_number(syn("1 - 0.3")));
  CHECK_FALSE(domain::param_is_number(syn("high")));
  CHECK_FALSE(domain::param_is_number(syn("f(1)")));
}
