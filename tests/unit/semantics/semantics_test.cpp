// Unit tests of semantics/: interned states and the Engine (Final, turn, wake
// times, Poss, effects, initial states), against LANGUAGE.md section 4.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "../support/test_helpers.hpp"
#include "ast/printer.hpp"
#include "semantics/engine.hpp"
#include "semantics/state.hpp"

using namespace pg;
using pg::semantics::RuntimeError;
using pg::semantics::TurnKind;
using pg::support::Num;
using pgtest::term;
using pgtest::World;
using pg::ast::T;
using pg::semantics::State;

namespace {

const char* kDomain = R"pg(
fluent(fl).
fluent(x, number).
fluent(y, number).
fluent(loc, [hall, lab]).
action(a).
action(b).
action(swap, [x := y, y := x]).
action(twice, [x := 1, x := 2]).
action(incx, [x := x + 1]).
action(blocked).
poss(blocked, fl).
initially(x, 1).
initially(y, 2).
)pg";


}  // namespace

// ------------------------------------------------------------------ states

TEST_CASE("state: equal states intern to one pointer, whatever the assignment order", "[semantics][state]") {
  World w(kDomain);
  REQUIRE(w.ok());
  T x = term("x"), y = term("y"), fl = term("fl");
  State s1 = semantics::make_state(w.d, Num(0), {{x, term("3")}, {y, term("4")}, {fl, term("true")}});
  State s2 = semantics::make_state(w.d, Num(0), {{fl, term("true")}, {y, term("4")}, {x, term("3")}});
  CHECK(s1 == s2);
  // Different time: a different state.
  State s3 = semantics::make_state(w.d, Num(1), {{x, term("3")}, {y, term("4")}, {fl, term("true")}});
  CHECK(s1 != s3);
  CHECK(semantics::with_start(s3, Num(0)) == s1);
  // Applying updates in two orders gives the same state.
  State base = w.s0();
  State u1 = semantics::with_updates(w.d, semantics::with_updates(w.d, base, {{x, term("3")}}), {{y, term("4")}});
  State u2 = semantics::with_updates(w.d, semantics::with_updates(w.d, base, {{y, term("4")}}), {{x, term("3")}});
  CHECK(u1 == u2);
  CHECK(semantics::value_of(w.d, u1, x) == term("3"));
  // Later updates of one key win.
  State u3 = semantics::with_updates(w.d, base, {{x, term("3")}, {x, term("5")}});
  CHECK(semantics::value_of(w.d, u3, x) == term("5"));
}

TEST_CASE("state: default values are not stored", "[semantics][state]") {
  World w(kDomain);
  REQUIRE(w.ok());
  T fl = term("fl"), x = term("x"), loc = term("loc");
  State empty = w.s0();
  CHECK(empty->kv().empty());
  // Relational fluent: false is the default.
  State sf = semantics::make_state(w.d, Num(0), {{fl, term("false")}});
  CHECK(sf == empty);
  CHECK(sf->kv().empty());
  // Number fluent: 0 is the default.
  CHECK(semantics::make_state(w.d, Num(0), {{x, term("0")}}) == empty);
  // Enum fluent: nil is the default.
  CHECK(semantics::make_state(w.d, Num(0), {{loc, term("nil")}}) == empty);
  // Set then clear returns to the same state.
  State st = semantics::with_updates(w.d, empty, {{fl, term("true")}});
  CHECK(st != empty);
  CHECK(semantics::with_updates(w.d, st, {{fl, term("false")}}) == empty);
  CHECK(semantics::value_of(w.d, empty, fl) == term("false"));
  CHECK(semantics::value_of(w.d, empty, x) == term("0"));
  CHECK(semantics::value_of(w.d, empty, term("reg(fork)")) == term("nil"));
}

// ------------------------------------------------------------------ Final

TEST_CASE("engine: Final", "[semantics][final]") {
  World w(kDomain);
  REQUIRE(w.ok());
  auto& e = w.eng();
  State s = w.s0();
  CHECK(e.final(term("nil"), s));
  CHECK(e.final(term("[nil, nil]"), s));
  CHECK(e.final(term("[]"), s));
  CHECK(e.final(term("print(\"hi\")"), s));
  // if with a false condition and no else is Final; with an action else it is not.
  CHECK(e.final(term("if(fl, a)"), s));
  CHECK_FALSE(e.final(term("if(fl, nil, a)"), s));
  CHECK_FALSE(e.final(term("if(neg(fl), a)"), s));
  // while with a false condition is Final; with a true condition iff its body is.
  CHECK(e.final(term("while(fl, a)"), s));
  CHECK_FALSE(e.final(term("while(neg(fl), a)"), s));
  CHECK(e.final(term("while(neg(fl), nil)"), s));
  // withPol(A, B) iff Final(B).
  CHECK(e.final(term("withPol(a, nil)"), s));
  CHECK_FALSE(e.final(term("withPol(nil, a)"), s));
  // conc iff both.
  CHECK_FALSE(e.final(term("conc(nil, a)"), s));
  CHECK_FALSE(e.final(term("conc(a, nil)"), s));
  CHECK(e.final(term("conc(nil, [])"), s));
  // actions, tests, prob are never Final.
  CHECK_FALSE(e.final(term("a"), s));
  CHECK_FALSE(e.final(term("?(true)"), s));
  CHECK_FALSE(e.final(term("prob(0.5, nil, nil)"), s));
  CHECK_FALSE(e.final(term("[nil, a]"), s));
  // let / foreach as their expansion.
  CHECK(e.final(term("let(X = 1, if(X = 2, a))"), s));
  CHECK_FALSE(e.final(term("let(X = 2, if(X = 2, a))"), s));
  CHECK(e.final(term("foreach(X : [], a)"), s));
  CHECK_FALSE(e.final(term("foreach(X : [1], a)"), s));
}

// ------------------------------------------------------------------ turn

TEST_CASE("engine: turn of primitive actions, tests and Done", "[semantics][turn]") {
  World w(kDomain);
  REQUIRE(w.ok());
  auto& e = w.eng();
  State s = w.s0();
  auto t = e.turn(term("nil"), s);
  CHECK(t.kind == TurnKind::Done);
  // Action: STEP{(1, nil, do(A, s))}.
  t = e.turn(term("incx"), s);
  REQUIRE(t.kind == TurnKind::Step);
  REQUIRE(t.n == 1);
  CHECK(t.br[0].p == Num(1));
  CHECK(t.br[0].prog == term("nil"));
  CHECK(t.br[0].action == term("incx"));
  // x is initially 1 by `initially`, but s0 is the all-default state: x = 0, so incx makes 1.
  CHECK(semantics::value_of(w.d, t.br[0].s, term("x")) == term("1"));
  // Test that holds: STEP{(1, nil, s)} with no action.
  t = e.turn(term("?(neg(fl))"), s);
  REQUIRE(t.kind == TurnKind::Step);
  REQUIRE(t.n == 1);
  CHECK(t.br[0].s == s);
  CHECK(t.br[0].action == nullptr);
  CHECK(t.br[0].prog == term("nil"));
  // Test that does not hold and does not depend on time: WAIT(never).
  t = e.turn(term("?(fl)"), s);
  CHECK(t.kind == TurnKind::Wait);
  CHECK_FALSE(t.wake.has_value());
  // Poss false: WAIT(never).
  t = e.turn(term("blocked"), s);
  CHECK(t.kind == TurnKind::Wait);
  CHECK_FALSE(t.wake.has_value());
  // ... and possible once fl holds.
  State sfl = semantics::with_updates(w.d, s, {{term("fl"), term("true")}});
  t = e.turn(term("blocked"), sfl);
  CHECK(t.kind == TurnKind::Step);
}

TEST_CASE("engine: turn of prob gives two branches tossHead/tossTail", "[semantics][turn]") {
  World w(kDomain);
  REQUIRE(w.ok());
  auto& e = w.eng();
  State s = w.s0();
  auto t = e.turn(term("prob(0.3, a, b)"), s);
  REQUIRE(t.kind == TurnKind::Step);
  REQUIRE(t.n == 2);
  // (0.3, a, do(tossHead, s)), (1 - 0.3 = 0.7, b, do(tossTail, s)); exact.
  CHECK(t.br[0].p.identical(Num::ratio(3, 10)));
  CHECK(t.br[0].prog == term("a"));
  CHECK(t.br[0].action == term("tossHead"));
  CHECK(t.br[0].s == s);  // tossHead has no effects
  CHECK(t.br[1].p.identical(Num::ratio(7, 10)));
  CHECK(t.br[1].prog == term("b"));
  CHECK(t.br[1].action == term("tossTail"));
  // prob(P, A) = prob(P, A, nil).
  t = e.turn(term("prob(0.25, a)"), s);
  REQUIRE(t.n == 2);
  CHECK(t.br[1].prog == term("nil"));
  CHECK(t.br[1].p.identical(Num::ratio(3, 4)));
  // The probability is evaluated in s: x = 0 in s0, so prob(x / 2 + 0.5, ...) is 1/2.
  t = e.turn(term("prob(x / 2 + 0.5, a, b)"), s);
  REQUIRE(t.kind == TurnKind::Step);
  CHECK(t.br[0].p.identical(Num::ratio(1, 2)));
  // Outside [0, 1]: a runtime error.
  CHECK_THROWS_AS(e.turn(term("prob(1.5, a, b)"), s), RuntimeError);
  CHECK_THROWS_AS(e.turn(term("prob(-0.1, a, b)"), s), RuntimeError);
}

TEST_CASE("engine: turn of sequences, if, while, let", "[semantics][turn]") {
  World w(kDomain);
  REQUIRE(w.ok());
  auto& e = w.eng();
  State s = w.s0();
  // [nil, a]: the finished head is dropped: SILENT([a]), which pgolog writes
  // as plain `a` ([X] and X have the same turns; docs/language.md).
  auto t = e.turn(term("[nil, a]"), s);
  REQUIRE(t.kind == TurnKind::Silent);
  CHECK(t.prog == term("a"));
  // [a, b]: the head steps, the rest is kept: STEP{(1, [nil, b], ...)}.
  t = e.turn(term("[a, b]"), s);
  REQUIRE(t.kind == TurnKind::Step);
  CHECK(t.br[0].prog == term("[nil, b]"));
  CHECK(t.br[0].action == term("a"));
  // [if(fl, a, b), c]: SILENT([b, c]) (the if commits, inside the sequence).
  t = e.turn(term("[if(fl, a, b), a]"), s);
  REQUIRE(t.kind == TurnKind::Silent);
  CHECK(t.prog == term("[b, a]"));
  // [?(fl), a]: the head waits: WAIT(never).
  t = e.turn(term("[?(fl), a]"), s);
  CHECK(t.kind == TurnKind::Wait);
  CHECK_FALSE(t.wake.has_value());
  // if(F, A, B): SILENT(F[s] ? A : B).
  t = e.turn(term("if(neg(fl), a, b)"), s);
  REQUIRE(t.kind == TurnKind::Silent);
  CHECK(t.prog == term("a"));
  // while(F, P) with F true: SILENT([P, while(F, P)]).
  t = e.turn(term("while(neg(fl), a)"), s);
  REQUIRE(t.kind == TurnKind::Silent);
  CHECK(t.prog == term("[a, while(neg(fl), a)]"));
  // let(X = x + 1, ...) binds X to the value now (x = 0 in s0, so 1).
  t = e.turn(term("let(X = x + 1, ?(x = X))"), s);
  REQUIRE(t.kind == TurnKind::Silent);
  CHECK(t.prog == term("?(x = 1)"));
  // foreach expands to the sequence of instances.
  t = e.turn(term("foreach(X : [1, 2], assign(x, X))"), s);
  REQUIRE(t.kind == TurnKind::Silent);
  CHECK(t.prog == term("[assign(x, 1), assign(x, 2)]"));
  // A procedure call expands: waitTime(5) from the prelude.
  t = e.turn(term("waitTime(5)"), s);
  REQUIRE(t.kind == TurnKind::Silent);
  // waitTime is the prelude's: its statements are located at the call (ast/occurrence.hpp).
  CHECK(pg::ast::relocate(t.prog, 0) == term("let(T = start, ?(start >= T + 5))"));
}

TEST_CASE("engine: turn of withPol and conc", "[semantics][turn]") {
  World w(kDomain);
  REQUIRE(w.ok());
  auto& e = w.eng();
  State s = w.s0();
  // Both can step now: the policy (first argument) has priority.
  auto t = e.turn(term("withPol(a, b)"), s);
  REQUIRE(t.kind == TurnKind::Step);
  CHECK(t.br[0].action == term("a"));
  CHECK(t.br[0].prog == term("withPol(nil, b)"));
  // The policy waits (never): the main program steps.
  t = e.turn(term("withPol(?(fl), b)"), s);
  REQUIRE(t.kind == TurnKind::Step);
  CHECK(t.br[0].action == term("b"));
  CHECK(t.br[0].prog == term("withPol(?(fl), nil)"));
  // The policy is done: SILENT(main).
  t = e.turn(term("withPol(nil, b)"), s);
  REQUIRE(t.kind == TurnKind::Silent);
  CHECK(t.prog == term("b"));
  // The policy's silent step comes first.
  t = e.turn(term("withPol(if(fl, a, b), a)"), s);
  REQUIRE(t.kind == TurnKind::Silent);
  CHECK(t.prog == term("withPol(b, a)"));
  // Both wait: WAIT(min wake) = min(10, 5) = 5; never vs 10 = 10; both never = never.
  t = e.turn(term("withPol(?(start >= 10), ?(start >= 5))"), s);
  REQUIRE(t.kind == TurnKind::Wait);
  REQUIRE(t.wake);
  CHECK(*t.wake == Num(5));
  t = e.turn(term("withPol(?(fl), ?(start >= 10))"), s);
  REQUIRE(t.kind == TurnKind::Wait);
  REQUIRE(t.wake);
  CHECK(*t.wake == Num(10));
  t = e.turn(term("withPol(?(start >= 10), ?(fl))"), s);
  REQUIRE(t.kind == TurnKind::Wait);
  REQUIRE(t.wake);
  CHECK(*t.wake == Num(10));
  t = e.turn(term("withPol(?(fl), blocked)"), s);
  REQUIRE(t.kind == TurnKind::Wait);
  CHECK_FALSE(t.wake.has_value());
  // conc: when B is done and A waits, SILENT(A).
  t = e.turn(term("conc(?(fl), nil)"), s);
  REQUIRE(t.kind == TurnKind::Silent);
  CHECK(t.prog == term("?(fl)"));
  // conc: A done → SILENT(B).
  t = e.turn(term("conc(nil, a)"), s);
  REQUIRE(t.kind == TurnKind::Silent);
  CHECK(t.prog == term("a"));
  // conc with both able to step: A first.
  t = e.turn(term("conc(a, b)"), s);
  REQUIRE(t.kind == TurnKind::Step);
  CHECK(t.br[0].action == term("a"));
  CHECK(t.br[0].prog == term("conc(nil, b)"));
  // prob inside withPol's main program: both branches wrapped.
  t = e.turn(term("withPol(?(fl), prob(0.5, a, b))"), s);
  REQUIRE(t.kind == TurnKind::Step);
  REQUIRE(t.n == 2);
  CHECK(t.br[0].prog == term("withPol(?(fl), a)"));
  CHECK(t.br[1].prog == term("withPol(?(fl), b)"));
}

// ------------------------------------------------------------------ wake times

TEST_CASE("engine: wake times are exact", "[semantics][wake]") {
  World w(kDomain);
  REQUIRE(w.ok());
  auto& e = w.eng();
  State s = w.s0();  // now = 0
  auto wake = [&](const char* f) { return e.wake(term(f), s); };
  // start >= 10 from now 0: 10.
  REQUIRE(wake("start >= 10"));
  CHECK(*wake("start >= 10") == Num(10));
  // Conjunction: the later threshold, 7.
  REQUIRE(wake("start >= 3 & start >= 7"));
  CHECK(*wake("start >= 3 & start >= 7") == Num(7));
  // Disjunction: the earlier, 3.
  REQUIRE(wake("start >= 3 v start >= 7"));
  CHECK(*wake("start >= 3 v start >= 7") == Num(3));
  // Equality: exactly 4.
  REQUIRE(wake("start = 4"));
  CHECK(*wake("start = 4") == Num(4));
  // Closed upper side: start =< ... is already true; a window [5, 6]: 5.
  REQUIRE(wake("start >= 5 & start =< 6"));
  CHECK(*wake("start >= 5 & start =< 6") == Num(5));
  // Exact fractions: start * 3 >= 1 → 1/3.
  REQUIRE(wake("start * 3 >= 1"));
  CHECK(wake("start * 3 >= 1")->identical(Num::ratio(1, 3)));
  // A threshold computed from fluents: start >= y + 0.5 with y = 0 in s0 → 1/2.
  REQUIRE(wake("start >= y + 0.5"));
  CHECK(wake("start >= y + 0.5")->identical(Num::ratio(1, 2)));
  // all(X : [1, 2, 3], start >= X): all three hold from 3.
  REQUIRE(wake("all(X : [1, 2, 3], start >= X)"));
  CHECK(*wake("all(X : [1, 2, 3], start >= X)") == Num(3));
  // some(X : [4, 2, 3], start >= X): 2.
  REQUIRE(wake("some(X : [4, 2, 3], start >= X)"));
  CHECK(*wake("some(X : [4, 2, 3], start >= X)") == Num(2));
  // Time-independent and false: never.
  CHECK_FALSE(wake("fl").has_value());
  CHECK_FALSE(wake("x = 5").has_value());
  // Thresholds in the past: never (start < 0 will not hold again).
  CHECK_FALSE(wake("start < 0").has_value());
  // Open interval start > 5: no earliest time: a RuntimeError.
  CHECK_THROWS_AS(wake("start > 5"), RuntimeError);
  // From a later now: start >= 10 at now 12 is ... already true; waitTime-style from now 3: 13.
  State s3 = w.s0(Num(3));
  REQUIRE(e.wake(term("start >= 13"), s3));
  CHECK(*e.wake(term("start >= 13"), s3) == Num(13));
}

TEST_CASE("engine: open-interval wake error names the problem", "[semantics][wake]") {
  World w(kDomain);
  REQUIRE(w.ok());
  auto& e = w.eng();
  try {
    e.wake(term("start > 5"), w.s0());
    FAIL("expected a RuntimeError");
  } catch (const RuntimeError& err) {
    CHECK(err.message.find(">=") != std::string::npos);
  }
  // Through turn: ?(start > 5) also reports it.
  CHECK_THROWS_AS(e.turn(term("?(start > 5)"), w.s0()), RuntimeError);
}

// ------------------------------------------------------------------ effects

TEST_CASE("engine: effects are simultaneous; later effects on one fluent win", "[semantics][effects]") {
  World w(kDomain);
  REQUIRE(w.ok());
  auto& e = w.eng();
  State s = semantics::make_state(w.d, Num(0), {{term("x"), term("1")}, {term("y"), term("2")}});
  // [x := y, y := x] swaps: right sides read the state before the action.
  State t = e.apply(term("swap"), s);
  CHECK(semantics::value_of(w.d, t, term("x")) == term("2"));
  CHECK(semantics::value_of(w.d, t, term("y")) == term("1"));
  // Swapping twice returns the original (interned) state.
  CHECK(e.apply(term("swap"), t) == s);
  // [x := 1, x := 2]: the later wins.
  CHECK(semantics::value_of(w.d, e.apply(term("twice"), s), term("x")) == term("2"));
  // Built-ins: set, clip, assign, send, reply.
  State a = e.apply(e.ground_action(term("set(fl)"), s), s);
  CHECK(e.holds(term("fl"), a));
  CHECK(e.apply(e.ground_action(term("clip(fl)"), a), a) == s);
  State b = e.apply(e.ground_action(term("assign(x, x + 4)"), s), s);
  CHECK(semantics::value_of(w.d, b, term("x")) == term("5"));
  State c = e.apply(term("send(fork, inspect)"), s);
  CHECK(e.holds(term("reg(fork) = inspect"), c));
  CHECK(e.apply(term("reply(fork, nil)"), c) == s);
  // Action arguments are evaluated when the action happens (a fluent stands for its value).
  CHECK(e.ground_action(term("send(fork, y + 1)"), s) == term("send(fork, 3)"));
  CHECK(e.ground_action(term("send(fork, x)"), s) == term("send(fork, 1)"));
}

TEST_CASE("engine: tUpdate backwards is an error", "[semantics][effects]") {
  World w(kDomain);
  REQUIRE(w.ok());
  auto& e = w.eng();
  State s5 = w.s0(Num(5));
  // LANGUAGE.md §2: tUpdate(T) needs T >= start, "else error" - so it is
  // possible (not a block) and applying it raises the error.
  CHECK(e.poss(term("tUpdate(3)"), s5));
  CHECK(e.poss(term("tUpdate(5)"), s5));
  CHECK_THROWS_AS(e.apply(term("tUpdate(3)"), s5), RuntimeError);
  State s7 = e.apply(term("tUpdate(7)"), s5);
  CHECK(s7->start == Num(7));
  CHECK(s7 == w.s0(Num(7)));
}

// ------------------------------------------------------------------ initial states

TEST_CASE("engine: initial_states is the product of independent priors", "[semantics][initial]") {
  World w(R"pg(
fluent(a).
fluent(b).
fluent(n, number).
initially(a, [0.3 : true, 0.7 : false]).
initially(b, [0.5 : true, 0.5 : false]).
initially(n, 4).
)pg");
  REQUIRE(w.ok());
  auto& e = w.eng();
  auto init = e.initial_states();
  // 2 x 2 = 4 states: (a,b) = (T,T) 0.3*0.5 = 0.15, (T,F) 0.15, (F,T) 0.7*0.5 = 0.35, (F,F) 0.35.
  REQUIRE(init.size() == 4);
  std::map<std::pair<bool, bool>, Num> m;
  Num total(0);
  for (auto& [wt, s] : init) {
    CHECK(s->start == Num(0));
    CHECK(semantics::value_of(w.d, s, term("n")) == term("4"));
    m[{e.holds(term("a"), s), e.holds(term("b"), s)}] = wt;
    total = total + wt;
  }
  REQUIRE(m.size() == 4);
  CHECK(m[{true, true}].identical(Num::ratio(3, 20)));
  CHECK(m[{true, false}].identical(Num::ratio(3, 20)));
  CHECK(m[{false, true}].identical(Num::ratio(7, 20)));
  CHECK(m[{false, false}].identical(Num::ratio(7, 20)));
  CHECK(total.identical(Num(1)));
}

TEST_CASE("engine: unnormalised initial weights are normalised", "[semantics][initial]") {
  World w(R"pg(
fluent(a).
initially(a, [3 : true, 1 : false]).
)pg");
  REQUIRE(w.ok());
  auto init = w.eng().initial_states();
  REQUIRE(init.size() == 2);
  // 3/(3+1) and 1/(3+1).
  for (auto& [wt, s] : init) CHECK(wt.identical(w.eng().holds(term("a"), s) ? Num::ratio(3, 4) : Num::ratio(1, 4)));
}

TEST_CASE("engine: formulas and values", "[semantics][eval]") {
  World w(R"pg(
domain(widget, [w1, w2, w3]).
fluent(ok(widget)).
fluent(n, number).
initially(ok(w1), true).
initially(ok(w2), true).
initially(n, 3).
)pg");
  REQUIRE(w.ok());
  auto& e = w.eng();
  auto init = e.initial_states();
  REQUIRE(init.size() == 1);
  State s = init[0].second;
  CHECK(e.holds(term("ok(w1) & ok(w2)"), s));
  CHECK_FALSE(e.holds(term("ok(w3)"), s));
  CHECK(e.holds(term("some(X : widget, neg(ok(X)))"), s));
  CHECK_FALSE(e.holds(term("all(X : widget, ok(X))"), s));
  CHECK(e.holds(term("ok(w3) => false"), s));
  CHECK(e.holds(term("ok(w1) <=> ok(w2)"), s));
  CHECK(e.holds(term("n * 2 = 6"), s));
  CHECK(e.holds(term("n / 2 = 1.5"), s));
  CHECK(e.holds(term("n \\= 4"), s));
  CHECK(e.holds(term("0.1 + 0.2 = 0.3"), s));  // exact
  CHECK(e.number_value(term("n - 5"), s) == Num(-2));
  CHECK_THROWS_AS(e.holds(term("X = 1"), s), RuntimeError);         // unbound variable
  CHECK_THROWS_AS(e.number_value(term("n / 0"), s), RuntimeError);  // division by zero
  CHECK_THROWS_AS(e.holds(term("bel(n = 3) > 0"), s), RuntimeError);  // no belief state
}

TEST_CASE("engine: nested quantifiers, their instances kept per formula", "[semantics][eval]") {
  // r is a cycle a -> b -> c -> a: everyone has a successor and a
  // predecessor, nobody is related to all three.
  World w(R"pg(
domain(d, [a, b, c]).
fluent(r(d, d)).
fluent(n, number).
initially(r(a, b), true).
initially(r(b, c), true).
initially(r(c, a), [0.5 : true, 0.5 : false]).
)pg");
  REQUIRE(w.ok());
  auto& e = w.eng();
  auto init = e.initial_states();
  REQUIRE(init.size() == 2);
  for (int round = 0; round < 2; ++round) {  // (the second round reads the kept instances)
    for (auto& [wt, s] : init) {
      const bool cycle = e.holds(term("r(c, a)"), s);
      CHECK(e.holds(term("all(X : d, some(Y : d, r(X, Y)))"), s) == cycle);      // c's successor is a
      CHECK(e.holds(term("all(Y : d, some(X : d, r(X, Y)))"), s) == cycle);      // a's predecessor is c
      CHECK_FALSE(e.holds(term("some(X : d, all(Y : d, r(X, Y)))"), s));
      CHECK(e.holds(term("some(X : d, some(Y : d, r(X, Y) & r(Y, c)))"), s));   // a -> b -> c
    }
  }
  // More quantified formulas than the engine keeps (4096), each with an
  // inner one per element: the instances being read are not dropped while
  // an inner formula is instantiated (ASan would see it).
  State s = init[0].second;
  const bool cycle = e.holds(term("r(c, a)"), s);
  int agree = 0;
  for (int k = 0; k < 5000; ++k) {
    const std::string f = "all(X : d, some(Y : d, r(X, Y) v " + std::to_string(k) + " < 0))";
    agree += e.holds(term(f.c_str()), s) == cycle;
  }
  CHECK(agree == 5000);
}
