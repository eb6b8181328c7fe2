// Unit tests of the footprint cache (projection/stepper.cpp,
// docs/architecture.md "Footprints"): a resolution answers every state that
// agrees on the fluents its walk read, an assigned fluent counting as read.
// Every value is computed by hand; each program is also projected with the
// footprints off and by the absolute engine, with the same counts.
#include <catch2/catch.hpp>

#include <map>
#include <string>
#include <vector>

#include "../support/projection_helpers.hpp"
#include "../support/test_helpers.hpp"
#include "projection/exact.hpp"
#include "projection/stepper.hpp"
#include "support/weight.hpp"

using namespace pg;
using pg::ast::T;
using pg::projection::Limits;
using pg::projection::Outcome;
using pg::projection::PlainStepper;
using pg::projection::Start;
using pg::support::Rational;
using pgtest::finals_by;
using pgtest::starts_for;
using pgtest::term;
using pgtest::World;

namespace {


// f1, f2, g: independent fair priors (four or eight initial states that the
// projection holds side by side). mark/unmark assign f1 without reading it:
// a resolution that assigns f1 depends on its old value, else the empty
// change computed where f1 was already true would be handed to a state
// where it is false (or, for unmark, the other way round; the roots are
// taken in one order, so one of the two programs would go wrong).
const char* kDomain = R"pg(
fluent(f1).
fluent(f2).
fluent(g).
fluent(count, number).
action(mark, [f1 := true]).
action(unmark, [f1 := false]).
action(mark2, [f2 := true]).
action(bump, [count := count + 1]).
initially(f1, [0.5 : true, 0.5 : false]).
initially(f2, [0.5 : true, 0.5 : false]).
initially(g, [0.5 : true, 0.5 : false]).
proc(marks, [mark, mark2, waitTime(1)]).
proc(unmarks, [unmark, waitTime(1)]).
% g is read only after the wait: at time 0 the roots that differ in g alone
% share every resolution.
proc(later, [mark, waitTime(1), if(g, bump), prob(0.25, bump), waitTime(1), if(f2, bump)]).
)pg";

}  // namespace

TEST_CASE("footprint: an assignment depends on the value it replaces", "[footprint]") {
  World w(kDomain);
  INFO(w.errors());
  REQUIRE(w.ok());
  Limits lim;
  lim.collect_min = 16;  // collect often: the footprints' terms are roots
  {
    PlainStepper st(w.eng(), true);
    auto o = projection::project_exact<Rational>(st, starts_for(w, term("marks")), lim);
    REQUIRE_FALSE(o.error);
    CHECK(o.final == Rational(1));
    auto f1 = finals_by(w, o, "f1"), f2 = finals_by(w, o, "f2");
    CHECK(f1["true"] == Rational(1));
    CHECK(f1.count("false") == 0);
    CHECK(f2["true"] == Rational(1));
    // g is never read: the roots that differ in g alone share resolutions.
    CHECK(st.footprint_hits() > 0);
  }
  {
    PlainStepper st(w.eng(), true);
    auto o = projection::project_exact<Rational>(st, starts_for(w, term("unmarks")), lim);
    REQUIRE_FALSE(o.error);
    auto f1 = finals_by(w, o, "f1");
    CHECK(f1["false"] == Rational(1));
    CHECK(f1.count("true") == 0);
    CHECK(st.footprint_hits() > 0);
  }
}

TEST_CASE("footprint: hand values, and the same counts as without footprints", "[footprint]") {
  World w(kDomain);
  REQUIRE(w.ok());
  Limits lim;
  lim.collect_min = 16;
  // later: count = [g] + [the bump of probability 1/4] + [f2], three
  // independent events, Bernoulli(1/2) + Bernoulli(1/4) + Bernoulli(1/2):
  //   P(0) = 1/2 * 3/4 * 1/2 = 6/32 = 3/16
  //   P(1) = 1/2*3/4*1/2 + 1/2*1/4*1/2 + 1/2*3/4*1/2 = (6 + 2 + 6)/32 = 7/16
  //   P(2) = 1/2*1/4*1/2 + 1/2*3/4*1/2 + 1/2*1/4*1/2 = (2 + 6 + 2)/32 = 5/16
  //   P(3) = 1/2 * 1/4 * 1/2 = 2/32 = 1/16
  for (const char* p : {"marks", "unmarks", "later"}) {
    INFO(p);
    auto starts = starts_for(w, term(p));
    semantics::Engine ea(w.d), ef(w.d), en(w.d);
    PlainStepper abs(ea, false), fp(ef, true), nofp(en, true);
    nofp.set_footprints(false);
    auto oa = projection::project_exact<Rational>(abs, starts, lim);
    auto of = projection::project_exact<Rational>(fp, starts, lim);
    auto on = projection::project_exact<Rational>(nofp, starts, lim);
    REQUIRE_FALSE(oa.error);
    REQUIRE_FALSE(of.error);
    REQUIRE_FALSE(on.error);
    CHECK(nofp.footprint_hits() == 0);
    CHECK(fp.footprint_hits() > 0);
    for (const char* expr : {"count", "f1", "f2", "g", "start"}) {
      INFO(expr);
      CHECK(finals_by(w, of, expr) == finals_by(w, oa, expr));
      CHECK(finals_by(w, on, expr) == finals_by(w, oa, expr));
    }
    CHECK(of.stats.configurations == oa.stats.configurations);
    CHECK(of.stats.transitions == oa.stats.transitions);
    CHECK(of.stats.merges == oa.stats.merges);
    CHECK(of.stats.peak_configurations == oa.stats.peak_configurations);
    CHECK(on.stats.configurations == oa.stats.configurations);
    if (std::string(p) == "later") {
      auto c = finals_by(w, of, "count");
      CHECK(c["0"] == Rational(3, 16));
      CHECK(c["1"] == Rational(7, 16));
      CHECK(c["2"] == Rational(5, 16));
      CHECK(c["3"] == Rational(1, 16));
    }
  }
}
