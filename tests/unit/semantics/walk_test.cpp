// Unit tests of semantics/walk: Brent's cycle detection, the instant guard
// (the one no-progress rule) and the walk over silent steps.
#include <catch2/catch.hpp>

#include "../support/test_helpers.hpp"
#include "semantics/walk.hpp"

using namespace pg;
using pg::semantics::CycleDetector;
using pg::semantics::TurnKind;
using pg::support::Num;
using pgtest::term;
using pgtest::World;

TEST_CASE("walk: Brent's detector finds a cycle entered late, within mu + 2 lambda keys", "[walk]") {
  // The sequence 0, 1, ..., mu-1, then mu, mu+1, ..., mu+lambda-1 repeating.
  for (uint64_t mu : {0u, 1u, 5u, 100u})
    for (uint64_t lambda : {1u, 2u, 7u, 64u, 1000u}) {
      CycleDetector d;
      uint64_t i = 0;
      for (;; ++i) {
        uint64_t x = i < mu ? i : mu + (i - mu) % lambda;
        if (!d.fresh({x, 7, 0})) break;
        REQUIRE(i < 4 * (mu + lambda) + 4);  // never runs away
      }
      // It stops only at a real repetition, and within the bound.
      CHECK(i >= mu + lambda);
      CHECK(i <= mu + 2 * lambda + std::max(mu, lambda));
    }
}

TEST_CASE("walk: a sequence without repetition is never reported", "[walk]") {
  CycleDetector d;
  for (uint64_t i = 0; i < 100000; ++i) REQUIRE(d.fresh({i, 0, 0}));
  CHECK(d.count() == 100000);
  d.reset();
  CHECK(d.count() == 0);
}

TEST_CASE("walk: keys differ in every component", "[walk]") {
  CycleDetector d;
  CHECK(d.fresh({1, 2, 3}));
  CHECK(d.fresh({1, 2, 4}));  // saved is {1,2,3} (power 1): a different key
  CHECK(d.fresh({1, 5, 4}));
  CHECK_FALSE(d.fresh({1, 5, 4}));  // {1,5,4} was saved when power reached 2
}

TEST_CASE("walk: the instant guard reports a recurring configuration, and not under --max-steps", "[walk]") {
  World w("fluent(x, number).\ninitially(x, 0).\naction(a).\nproc(main, while(true, a)).\n");
  REQUIRE(w.ok());
  ast::T p = term("[a, while(true, a)]");
  semantics::State s = w.s0();
  semantics::InstantGuard g(false);
  CHECK_FALSE(g.step(w.eng(), p, s, nullptr, Num(0)).has_value());
  auto err = g.step(w.eng(), p, s, nullptr, Num(0));  // the same configuration again
  REQUIRE(err.has_value());
  CHECK(err->message.find("returns to the same configuration at time 0") != std::string::npos);
  semantics::InstantGuard cut(true);
  for (int i = 0; i < 10; ++i) CHECK_FALSE(cut.step(w.eng(), p, s, nullptr, Num(0)).has_value());
  // A new time point forgets the configurations of the last one.
  semantics::InstantGuard g2(false);
  CHECK_FALSE(g2.step(w.eng(), p, s, nullptr, Num(0)).has_value());
  g2.new_instant();
  CHECK_FALSE(g2.step(w.eng(), p, s, nullptr, Num(1)).has_value());
}

TEST_CASE("walk: the instant guard stops a run whose state grows after kMaxInstantSteps", "[walk]") {
  World w("fluent(x, number).\ninitially(x, 0).\naction(inc, [x := x + 1]).\nproc(main, while(true, inc)).\n");
  REQUIRE(w.ok());
  ast::T p = term("[inc, while(true, inc)]");
  semantics::InstantGuard g(false);
  semantics::State s = w.s0();
  uint64_t n = 0;
  std::optional<semantics::RuntimeError> err;
  while (!(err = g.step(w.eng(), p, s, nullptr, Num(0)))) {
    s = w.eng().apply(term("inc"), s);  // x = 1, 2, 3, ...: never the same state
    ++n;
    REQUIRE(n <= semantics::kMaxInstantSteps);
  }
  CHECK(n == semantics::kMaxInstantSteps);
  CHECK(err->message.find("takes more than 100000 steps at time 0") != std::string::npos);
}

TEST_CASE("walk: silent steps up to the next move, with the prints passed", "[walk]") {
  World w("action(a).\nproc(main, [print(hello), if(true, a), b]).\naction(b).\n");
  REQUIRE(w.ok());
  semantics::Walk r = semantics::walk(w.eng(), term("[print(hello), if(true, a), b]"), w.s0());
  REQUIRE_FALSE(r.error.has_value());
  CHECK(r.turn.kind == TurnKind::Step);
  CHECK(r.prog == term("[a, b]"));  // print dropped, if decided: two silent steps
  REQUIRE(r.printed.size() == 1);
  CHECK(r.printed[0] == term("print(hello)"));
}

TEST_CASE("walk: an engine error is a value, not an exception", "[walk]") {
  World w("fluent(x, number).\ninitially(x, 0).\nproc(main, ?(1/x > 0)).\n");
  REQUIRE(w.ok());
  semantics::Walk r = semantics::walk(w.eng(), w.body("main"), w.s0());
  REQUIRE(r.error.has_value());
  CHECK(r.error->message == "division by zero in '1/x'");
}
