// Unit tests of relative time (semantics/reltime.cpp, docs/architecture.md
// "Relative time"): the '$now'(k) terms, shifting and making programs
// absolute, the validity of comparisons, and the relative stepper's cached
// resolutions against the absolute engine, exactly, on programs whose
// numbers are computed by hand.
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
using pg::semantics::State;
using pg::projection::Limits;
using pg::projection::Outcome;
using pg::projection::PlainStepper;
using pg::projection::Start;
using pg::support::Num;
using pg::support::Rational;
using pgtest::finals_by;
using pgtest::starts_for;
using pgtest::term;
using pgtest::World;

namespace {


const char* kDomain = R"pg(
fluent(heads, number).
fluent(last, number).
fluent(done).
action(up, [heads := heads + 1]).
action(down).
action(stamp, [last := start]).
action(finish, [done := true]).
% The coin loop counting heads.
proc(coins(N), while(start < N, [prob(0.5, up, down), waitTime(1)])).
% Waits of a tenth of a second, an absolute deadline, and a stored time.
proc(tenths, [waitTime(0.1), prob(0.5, up, down), waitTime(0.2), stamp, ?(start >= 2), prob(0.5, up, down)]).
% Two waits in parallel: the earlier one wakes first.
proc(race, conc([waitTime(3), up], [waitTime(2), prob(0.5, up, down), waitTime(2), finish])).
% A loop whose body waits a time that depends on the state.
proc(slow(N), while(start < N, [prob(0.5, up, down), waitTime(heads + 1)])).
% Roots that meet within their time point: after an up the run has one more
% test to pass, so the runs with equal heads meet at the loop (summaries of
% the two roots share their sub-graph below it).
proc(overlap(N), while(start < N, prob(0.5, [up, waitTime(1), ?(true)], waitTime(1)))).
% A branch of probability 0: its configurations are expanded and counted,
% but weigh nothing.
proc(zero(N), while(start < N, [prob(0, up, down), prob(0.5, up, down), waitTime(1)])).
)pg";

}  // namespace

TEST_CASE("reltime: start is '$now'(0) in relative mode, shift and absolute undo each other", "[reltime]") {
  World w(kDomain);
  INFO(w.errors());
  REQUIRE(w.ok());
  auto& e = w.eng();
  State s5 = w.s0(Num(5));
  e.set_relative(true);
  e.begin_validity(Num(5));
  T v = e.value_rel(term("start + 1"), s5);
  CHECK(e.is_now(v));
  CHECK(v->arg(0)->num == Num(1));
  // value() is always absolute: 5 + 1.
  CHECK(e.value(term("start + 1"), s5)->num == Num(6));
  e.set_relative(false);
  CHECK(e.value_rel(term("start + 1"), s5)->num == Num(6));

  // ?(start >= $now(0) + 1) at time 5 is ?(start >= 6), folded as
  // substitution folds; a jump by 1 makes it ?(start >= $now(-1) + 1).
  T args[1] = {ast::number(Num(0))};
  T now0 = ast::compound(ast::sym("$now"), args);
  T plus[2] = {now0, ast::number(Num(1))};
  T cmp[2] = {ast::names().t_start, ast::compound(ast::sym("+"), plus)};
  T test_args[1] = {ast::compound(ast::sym(">="), cmp)};
  T prog = ast::compound(ast::sym("?"), test_args);
  CHECK(e.absolute(prog, Num(5)) == term("?(start >= 6)"));
  T shifted = e.shift(prog, Num(1));
  CHECK(ast::show(shifted) == "?(start>='$now'(-1)+1)");
  CHECK(e.absolute(shifted, Num(6)) == term("?(start >= 6)"));
  CHECK(e.shift(prog, Num(0)) == prog);
}

TEST_CASE("reltime: the validity of a comparison with relative time", "[reltime]") {
  World w(kDomain);
  REQUIRE(w.ok());
  auto& e = w.eng();
  e.set_relative(true);
  {
    // start < 10 at time 3 (exact arithmetic): holds for every now < 10,
    // however far below.
    support::set_exact_arithmetic(true);
    e.begin_validity(Num(3));
    CHECK(e.holds(term("start < 10"), w.s0(Num(3))));
    const auto& v = e.validity();
    CHECK_FALSE(v.point);
    CHECK(v.contains(Num(3)));
    CHECK(v.contains(Num(8)));
    CHECK(v.contains(Num::ratio(19, 2)));
    CHECK_FALSE(v.contains(Num(10)));
    CHECK_FALSE(v.contains(Num(11)));
    CHECK(v.contains(Num(-1000000)));
    // start = 3 holds only at 3.
    e.begin_validity(Num(3));
    CHECK(e.holds(term("start = 3"), w.s0(Num(3))));
    CHECK(e.validity().point);
    // start >= start: the same at every time.
    e.begin_validity(Num(3));
    CHECK(e.holds(term("start >= start"), w.s0(Num(3))));
    CHECK(e.validity().contains(Num(-8)));
    CHECK(e.validity().contains(Num(8)));
    support::set_exact_arithmetic(false);
  }
  {
    // Double mode: the bound keeps clear of the comparison's tolerance.
    e.begin_validity(Num(3));
    CHECK(e.holds(term("start < 4"), w.s0(Num(3))));
    const auto& v = e.validity();
    CHECK_FALSE(v.point);
    CHECK(v.contains(Num(3)));
    CHECK(v.contains(Num::ratio(3999, 1000)));
    CHECK_FALSE(v.contains(Num(4)));
    // By hand: the answer holds while 4 - now > 4e-9 (1 + 4 + now), i.e.
    // below 4 - 3.6e-8, rounded down to a multiple of 2^-20 (9.5e-7): the
    // bound is 4 - 2^-20, and there is none below.
    CHECK(v.contains(Num::ratio((int64_t{4} << 20) - 2, int64_t{1} << 20)));
    CHECK_FALSE(v.contains(Num::ratio((int64_t{4} << 20) - 1, int64_t{1} << 20)));
    CHECK(v.contains(Num(-1000000000)));
    // start < 10^8 at 3: the tolerance at the bound is 4e-9 (1 + 10^8 +
    // 10^8) = 0.8 (the constant and the time, each up to 10^8).
    e.begin_validity(Num(3));
    CHECK(e.holds(term("start < 100000000"), w.s0(Num(3))));
    CHECK(e.validity().contains(Num::ratio(999999991, 10)));
    CHECK_FALSE(e.validity().contains(Num::ratio(999999993, 10)));
    // start + 1 > start: the difference is 1 at every time, the tolerance
    // 4e-9 (1 + 1 + |now|) reaches it at |now| = 2.5e8 - 2 (kept as a whole
    // number, strictly).
    e.begin_validity(Num(3));
    CHECK(e.holds(term("start + 1 > start"), w.s0(Num(3))));
    const auto& u = e.validity();
    CHECK_FALSE(u.point);
    CHECK(u.contains(Num(249999990)));
    CHECK(u.contains(Num(-249999990)));
    CHECK_FALSE(u.contains(Num(249999999)));
    CHECK_FALSE(u.contains(Num(-249999999)));
  }
  e.set_relative(false);
}

TEST_CASE("reltime: the relative stepper gives the absolute engine's results exactly", "[reltime]") {
  World w(kDomain);
  INFO(w.errors());
  REQUIRE(w.ok());
  struct Case {
    const char* prog;
    const char* expr;
  };
  for (Case c : {Case{"coins(12)", "heads"}, Case{"tenths", "heads"}, Case{"tenths", "last"},
                 Case{"race", "heads"}, Case{"slow(9)", "heads"}, Case{"slow(9)", "start"},
                 Case{"overlap(10)", "heads"}, Case{"zero(10)", "heads"}}) {
    INFO(c.prog << " by " << c.expr);
    auto starts = starts_for(w, term(c.prog));
    Limits lim;
    lim.collect_min = 16;  // collect often: the cache's terms are roots
    semantics::Engine ea(w.d), er(w.d);
    PlainStepper abs(ea, false), rel(er, true);
    auto oa = projection::project_exact<Rational>(abs, starts, lim);
    auto orl = projection::project_exact<Rational>(rel, starts, lim);
    REQUIRE_FALSE(oa.error);
    REQUIRE_FALSE(orl.error);
    CHECK(orl.final == oa.final);
    CHECK(orl.blocked == oa.blocked);
    CHECK(orl.cut == oa.cut);
    CHECK(finals_by(w, orl, c.expr) == finals_by(w, oa, c.expr));
    CHECK(orl.stats.configurations == oa.stats.configurations);
    CHECK(orl.stats.merges == oa.stats.merges);
    CHECK(orl.stats.transitions == oa.stats.transitions);
    CHECK(orl.stats.peak_configurations == oa.stats.peak_configurations);
    CHECK(oa.stats.replayed == 0);  // the absolute stepper has no summaries
    if (std::string(c.prog) == "coins(12)" || std::string(c.prog) == "overlap(10)" || std::string(c.prog) == "zero(10)") {
      CHECK(rel.cache_hits() > 0);
      // Whole time points answered from summaries (projection/summary.hpp).
      CHECK(orl.stats.replayed > 0);
    }
    // Double mode through the summaries: the same counts, the same masses
    // up to rounding.
    semantics::Engine eda(w.d), edr(w.d);
    PlainStepper dabs(eda, false), drel(edr, true);
    auto da = projection::project_exact<double>(dabs, starts, lim);
    auto dr = projection::project_exact<double>(drel, starts, lim);
    REQUIRE_FALSE(da.error);
    REQUIRE_FALSE(dr.error);
    CHECK(dr.final == Approx(da.final).epsilon(1e-12));
    CHECK(dr.stats.configurations == da.stats.configurations);
    CHECK(dr.stats.transitions == da.stats.transitions);
    CHECK(dr.stats.merges == da.stats.merges);
    // The post-order rebuilt from the roots (what a replay that reaches a
    // root not taken yet makes the driver do) gives the same results.
    Limits lr = lim;
    lr.rebuild_order = true;
    semantics::Engine ero(w.d);
    PlainStepper rro(ero, true);
    auto oro = projection::project_exact<Rational>(rro, starts, lr);
    REQUIRE_FALSE(oro.error);
    CHECK(oro.final == oa.final);
    CHECK(oro.blocked == oa.blocked);
    CHECK(finals_by(w, oro, c.expr) == finals_by(w, oa, c.expr));
    CHECK(oro.stats.configurations == oa.stats.configurations);
    CHECK(oro.stats.transitions == oa.stats.transitions);
  }
}

TEST_CASE("reltime: hand values through the cache", "[reltime]") {
  World w(kDomain);
  REQUIRE(w.ok());
  PlainStepper st(w.eng(), true);
  Limits lim;
  {
    // P(heads = 5) after 10 fair coins = C(10,5)/2^10 = 252/1024 = 63/256.
    auto o = projection::project_exact<Rational>(st, starts_for(w, term("coins(10)")), lim);
    REQUIRE_FALSE(o.error);
    auto m = finals_by(w, o, "heads");
    CHECK(m["5"] == Rational(63, 256));
    CHECK(m["0"] == Rational(1, 1024));
    CHECK(m["10"] == Rational(1, 1024));
    CHECK(o.stats.replayed > 0);
    // The same distribution where runs meet within a time point (overlap)
    // and past a branch of probability 0 (zero): Binomial(10, 1/2) again.
    for (const char* p : {"overlap(10)", "zero(10)"}) {
      INFO(p);
      auto o2 = projection::project_exact<Rational>(st, starts_for(w, term(p)), lim);
      REQUIRE_FALSE(o2.error);
      CHECK(o2.stats.replayed > 0);
      CHECK(o2.final == Rational(1));
      auto m2 = finals_by(w, o2, "heads");
      CHECK(m2["5"] == Rational(63, 256));
      CHECK(m2["10"] == Rational(1, 1024));
      CHECK(m2.count("11") == 0);
    }
  }
  {
    // tenths: stamp runs at 0.1 + 0.2 = 0.3 (last = 0.3 = 3/10) whatever the
    // coins did; ?(start >= 2) then waits until 2. heads: 0, 1, 2 with
    // 1/4, 1/2, 1/4.
    auto o = projection::project_exact<Rational>(st, starts_for(w, term("tenths")), lim);
    REQUIRE_FALSE(o.error);
    CHECK(o.final == Rational(1));
    auto last = finals_by(w, o, "last");
    REQUIRE(last.size() == 1);
    CHECK(last.begin()->first == "0.3");
    auto h = finals_by(w, o, "heads");
    CHECK(h["0"] == Rational(1, 4));
    CHECK(h["1"] == Rational(1, 2));
    CHECK(h["2"] == Rational(1, 4));
    auto t = finals_by(w, o, "start");
    REQUIRE(t.size() == 1);
    CHECK(t.begin()->first == "2");
  }
  {
    // race: the second branch wakes at 2 (a coin), the first at 3 (up), the
    // second again at 4 (finish): heads = 1 + coin, and the end at 4.
    auto o = projection::project_exact<Rational>(st, starts_for(w, term("race")), lim);
    REQUIRE_FALSE(o.error);
    auto h = finals_by(w, o, "heads");
    CHECK(h["1"] == Rational(1, 2));
    CHECK(h["2"] == Rational(1, 2));
    auto t = finals_by(w, o, "start");
    REQUIRE(t.size() == 1);
    CHECK(t.begin()->first == "4");
  }
}
