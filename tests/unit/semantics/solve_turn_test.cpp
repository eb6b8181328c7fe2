// Unit tests of the turns of solve and its choice points (semantics/
// engine_solve.cpp) and of the tie rule of projection/solve.cpp.
#include <catch2/catch.hpp>

#include "../support/test_helpers.hpp"
#include "projection/solve.hpp"

using namespace pg;
using pg::semantics::TurnKind;
using pgtest::term;
using pgtest::World;
using pg::ast::T;
using pg::support::Num;

TEST_CASE("solve begins with a silent step that fixes its horizon end", "[solve]") {
  World w("fluent(r, number).\naction(a).\naction(b).\nproc(p, solve(ndet(a, b), 5, r)).\n");
  REQUIRE(w.ok());
  auto t = w.eng().turn(w.body("p"), w.s0(Num(2)));
  REQUIRE(t.kind == TurnKind::Silent);
  REQUIRE(t.entered == t.prog);
  REQUIRE(ast::show(t.prog) == "'$solving'(ndet(a,b),7,r)");
  REQUIRE(!w.eng().final(t.prog, w.s0(Num(2))));
}

TEST_CASE("a choice point in a sequence inside a solve reports its options as whole programs", "[solve]") {
  World w("fluent(r, number).\naction(a).\naction(b).\naction(c).\n");
  REQUIRE(w.ok());
  T p = term("'$solving'([ndet([a, b]), c], 7, r)");
  auto t = w.eng().turn(p, w.s0());
  REQUIRE(t.kind == TurnKind::Choice);
  REQUIRE(t.options.size() == 2);
  REQUIRE(ast::show(t.options[0]) == "'$solving'([a,c],7,r)");
  REQUIRE(ast::show(t.options[1]) == "'$solving'([b,c],7,r)");
  REQUIRE(t.solving == t.options);
  REQUIRE(t.solving_at == p);
  REQUIRE(ast::show(t.labels[1]) == "b");
}

TEST_CASE("pickBest binds its variable to each element, labelled by the element", "[solve]") {
  World w("domain(room, [kitchen, office]).\nfluent(r, number).\naction(go(R)).\n");
  REQUIRE(w.ok());
  auto t = w.eng().turn(term("'$solving'(pickBest(X : room, go(X)), 3, r)"), w.s0());
  REQUIRE(t.kind == TurnKind::Choice);
  REQUIRE(ast::show(t.options[0]) == "'$solving'(go(kitchen),3,r)");
  REQUIRE(ast::show(t.labels[1]) == "office");
}

TEST_CASE("a running solve waits at most until its horizon end, and ends there", "[solve]") {
  World w("fluent(r, number).\n");
  REQUIRE(w.ok());
  T p = term("'$solving'(?(start >= 10), 4, r)");
  auto t = w.eng().turn(p, w.s0(Num(1)));
  REQUIRE(t.kind == TurnKind::Wait);
  REQUIRE(t.wake);
  REQUIRE(*t.wake == Num(4));
  auto never = w.eng().turn(term("'$solving'(?(false), 4, r)"), w.s0(Num(1)));
  REQUIRE(never.kind == TurnKind::Wait);
  REQUIRE(*never.wake == Num(4));
  auto end = w.eng().turn(p, w.s0(Num(4)));
  REQUIRE(end.kind == TurnKind::Silent);
  REQUIRE(end.prog->op == ast::Op::Nil);
}

TEST_CASE("ties go to the first option: a better value must exceed the tolerance", "[solve]") {
  REQUIRE_FALSE(projection::solve_better(0.7 + 0.1, 0.8));
  REQUIRE_FALSE(projection::solve_better(0.8, 0.7 + 0.1));
  REQUIRE(projection::solve_better(0.8 + 1e-6, 0.8));
  REQUIRE_FALSE(projection::solve_better(1e12 + 1, 1e12));  // relative tolerance
  REQUIRE_FALSE(projection::solve_better(support::Rational(1, 3), support::Rational(1, 3)));
  REQUIRE(projection::solve_better(support::Rational(1, 3) + support::Rational(1, 1000000000000LL), support::Rational(1, 3)));
}
