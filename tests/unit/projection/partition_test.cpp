// Unit tests of projection/partition: which fluents can change, the classes
// of initial situations that never meet, and class-by-class projection
// against the joint one (numbers by hand).
#include <catch2/catch.hpp>

#include "../support/test_helpers.hpp"
#include "projection/exact.hpp"
#include "projection/partition.hpp"

using namespace pg;
using pg::domain::sig;
using pgtest::term;
using pgtest::World;
using pg::ast::T;

namespace {

// a never changes; h and b(X) do. Two priors: a (1/2) and h in {0, 1} (1/2).
const char* kTwo = R"pg(
fluent(a).
fluent(b(X)).
fluent(h, number).
action(up, [h := h + 1]).
action(down).
action(mark(X), [b(X) := true]).
initially(a, [0.5 : true, 0.5 : false]).
initially(h, [0.5 : 0, 0.5 : 1]).
proc(main, while(start < 3, [if(a, prob(0.5, up, down), prob(0.9, up, down)), waitTime(1)])).
)pg";

uint64_t fl(const char* name, uint32_t arity) { return sig(ast::sym(name), arity); }

}  // namespace

TEST_CASE("partition: the fluents that effects and built-in actions change", "[projection][partition]") {
  World w(kTwo);
  INFO(w.errors());
  REQUIRE(w.ok());
  auto ch = projection::changing_fluents(w.d);
  REQUIRE(ch.has_value());
  CHECK(ch->count(fl("h", 0)));
  CHECK(ch->count(fl("b", 1)));
  CHECK(ch->count(fl("reg", 1)));
  CHECK_FALSE(ch->count(fl("a", 0)));

  // set(a) in any procedure makes a changing.
  World w2(std::string(kTwo) + "proc(p, set(a)).\n");
  REQUIRE(w2.ok());
  auto ch2 = projection::changing_fluents(w2.d);
  REQUIRE(ch2.has_value());
  CHECK(ch2->count(fl("a", 0)));

  // set(F) with F a parameter names its fluent only at run time: every
  // fluent may change, and there is one class.
  World w3(std::string(kTwo) + "proc(p(F), set(F)).\n");
  REQUIRE(w3.ok());
  CHECK_FALSE(projection::changing_fluents(w3.d).has_value());
  auto init3 = w3.eng().initial_states();
  auto one = projection::never_meeting_classes(w3.d, init3);
  REQUIRE(one.size() == 1);
  CHECK(one[0] == std::vector<size_t>{0, 1, 2, 3});
}

TEST_CASE("partition: classes by the values that never change", "[projection][partition]") {
  World w(kTwo);
  REQUIRE(w.ok());
  // The priors in order: (a, h) = (true, 0), (true, 1), (false, 0), (false, 1).
  auto init = w.eng().initial_states();
  REQUIRE(init.size() == 4);
  auto cls = projection::never_meeting_classes(w.d, init);
  REQUIRE(cls.size() == 2);
  CHECK(cls[0] == std::vector<size_t>{0, 1});
  CHECK(cls[1] == std::vector<size_t>{2, 3});
}

TEST_CASE("partition: class by class gives the joint numbers", "[projection][partition]") {
  World w(kTwo);
  REQUIRE(w.ok());
  auto init = w.eng().initial_states();
  auto cls = projection::never_meeting_classes(w.d, init);
  std::vector<projection::QuerySpec> qs{{"two", term("h = 2")}, {"mean", term("h")}};
  // By hand: three coins, heads with p = 1/2 if a (prob 1/2) else 9/10, from
  // h0 = 0 or 1 (1/2 each). P(h = 2) = 1/2 (1/2 (3/8 + 3/8) + 1/2 (243/1000
  // + 27/1000)) = (3/4 + 27/100) / 4 = 51/200; E[h] = 1/2 + (3/2 + 27/10) / 2 = 13/5.
  T prog = ast::atom("main");
  auto r = projection::project_exact_by_class<support::Rational>(w.d, init, cls, prog, {}, qs, true);
  CHECK(r.final_exact == "1");
  CHECK(r.queries[0].exact == "51/200");
  CHECK(r.queries[1].exact == "13/5");
  // The joint exploration expands the same configurations, with the peak of
  // both classes at once.
  projection::PlainStepper st(w.eng());
  std::vector<projection::Start> starts;
  for (auto& [wt, s] : init) starts.push_back({wt, projection::Config{prog, s, nullptr, 0}});
  auto o = projection::project_exact<support::Rational>(st, starts, {});
  auto joint = projection::make_report<support::Rational>(w.eng(), o, qs, true, nullptr);
  CHECK(joint.queries[0].exact == "51/200");
  CHECK(r.stats.configurations == o.stats.configurations);
  CHECK(r.stats.transitions == o.stats.transitions);
  CHECK(r.stats.merges == o.stats.merges);
  CHECK(r.stats.peak_configurations < o.stats.peak_configurations);
  // Double mode: the same values within rounding.
  auto rd = projection::project_exact_by_class<double>(w.d, init, cls, prog, {}, qs, false);
  CHECK(*rd.queries[0].value == Approx(0.255).epsilon(1e-12));
  CHECK(*rd.queries[1].value == Approx(2.6).epsilon(1e-12));
}
