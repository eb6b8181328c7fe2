// Unit tests of the collection during a run (online/run_collection.hpp):
// what it frees (states of earlier time points, beliefs nobody holds), what
// it keeps (the run's configuration, everything at the new time or later),
// and that a collected run ends as one that never collects.
#include <catch2/catch.hpp>

#include <string>

#include "../support/test_helpers.hpp"
#include "online/run.hpp"
#include "online/run_collection.hpp"
#include "support/weight.hpp"

using namespace pg;
using pg::support::Num;
using pg::support::Rational;
using pgtest::term;
using pgtest::World;
using pg::ast::T;
using pg::semantics::State;

namespace {

std::string shipreject_text() {
  std::string text = pgtest::read_file(pgtest::repo_file("programs/shipreject.pg"));
  REQUIRE_FALSE(text.empty());
  return text;
}

// bench/inspect_long.pg's plan: N inspections of the widget, each answered
// 10 s later by the inspection process.
std::string long_inspect(int n) {
  return shipreject_text() + "\nproc(longInspect, while(inspections < " + std::to_string(n) +
         ", [send(inspect, nil), send(fork, inspect), countInspection, ?(reg(inspect) \\= nil)])).\n";
}

// 0.7 / (0.7 + 0.3 * 0.1^k): Bel(neg(fl)) after k OKs (tests/unit/belief).
Rational after_k_oks(int k) {
  Rational tenth(1, 10), p(1);
  for (int i = 0; i < k; ++i) p *= tenth;
  return Rational(7, 10) / (Rational(7, 10) + Rational(3, 10) * p);
}

struct Outcome {
  std::string status;
  Num t;
  int64_t inspections = -1;
  Rational bel_not_flawed;
  size_t events = 0;
  size_t states_made = 0;  // interned states at the end minus at the start
};

// Runs longInspect(n) on the true world where the widget is fine (every
// inspection answers ok), collecting with `collect_min` (0: never).
Outcome run_inspections(int n, size_t collect_min) {
  World w(long_inspect(n), "inspect.pg");
  INFO(w.errors());
  REQUIRE(w.ok());
  semantics::Engine& e = w.eng();
  belief::Updater<Rational> u(e);
  auto b0 = u.initial(e.initial_states());
  State truth = nullptr;
  for (auto& en : b0->entries)
    if (semantics::value_of(w.d, en.s, term("fl")) == ast::names().t_false) truth = en.s;
  REQUIRE(truth != nullptr);
  online::RunOptions ro;
  ro.seed = 1;
  ro.collect_min = collect_min;
  Outcome o;
  const size_t states0 = semantics::interned_states();
  auto res = online::run_sim<Rational>(e, u, b0, truth, ast::atom(ast::names().kernel), ast::atom("longInspect"), ro,
                                       [&](const online::Event&) { ++o.events; });
  o.states_made = semantics::interned_states() - states0;
  o.status = res.status;
  o.t = res.t;
  REQUIRE(res.truth != nullptr);
  T v = semantics::value_of(w.d, res.truth, term("inspections"));
  REQUIRE(v->is_num());
  o.inspections = *v->num.as_int64();
  o.bel_not_flawed = u.bel(res.belief, term("neg(fl)"));
  return o;
}

}  // namespace

TEST_CASE("run collection: a run that collects ends as one that does not, in bounded memory", "[run_gc]") {
  const int n = 200;
  // The collected run first: the other then makes again what it freed (the
  // tables are the process's).
  Outcome collected = run_inspections(n, 1);  // at (nearly) every time point
  Outcome plain = run_inspections(n, 0);
  // By hand: n inspections, each 10 s (the reply comes 10 s after the fork;
  // the next starts at once), each 5 events (send(inspect, nil),
  // send(fork, inspect), the kernel's reply(fork, nil), countInspection,
  // reply(inspect, ok)), then the end event; every reply is ok, so the
  // belief is the one after n OKs.
  for (const Outcome* o : {&plain, &collected}) {
    CHECK(o->status == "final");
    CHECK(o->inspections == n);
    CHECK(o->t.identical(Num(10 * n)));
    CHECK(o->events == static_cast<size_t>(5 * n + 1));
    CHECK(o->bel_not_flawed == after_k_oks(n));
  }
  // Each inspection counts in a fluent, so every time point has states of
  // its own: at least one per inspection stays without collection; with
  // it, only what the last time points left.
  CHECK(plain.states_made >= static_cast<size_t>(n));
  CHECK(collected.states_made < static_cast<size_t>(n) / 4);
}

TEST_CASE("run collection: states from the given time on are kept, earlier ones freed", "[run_gc]") {
  World w("fluent(k, number).\n", "k.pg");
  REQUIRE(w.ok());
  REQUIRE(ast::gc::open());
  REQUIRE(semantics::state_gc::open());
  auto at = [&](int64_t t) { return semantics::make_state(w.d, Num(t), {{term("k"), ast::number(Num(7))}}); };
  State s1 = at(1), s2 = at(2), s3 = at(3);
  const uint64_t id2 = s2->id, id3 = s3->id;
  const size_t before = semantics::interned_states();
  semantics::state_gc::mark_from(Num(2));  // nobody holds s2 or s3: kept for their times
  semantics::state_gc::sweep();
  ast::gc::sweep();
  // By hand: of the three, s1 (start 1 < 2) is freed; s2 and s3 are the same states with the same ids.
  CHECK(semantics::interned_states() == before - 1);
  CHECK(at(2)->id == id2);
  CHECK(at(3)->id == id3);
  (void)s1;
  semantics::state_gc::close();
  ast::gc::close();
}

TEST_CASE("run collection: the updater frees the young beliefs not marked", "[run_gc]") {
  World w(shipreject_text(), "shipreject.pg");
  REQUIRE(w.ok());
  belief::Updater<Rational> u(w.eng());
  auto b0 = u.initial(w.eng().initial_states());
  // The actions and formulas are old (made before the scope): only the beliefs can go.
  T ax = term("send(a, x)"), ay = term("send(a, y)"), az = term("send(a, z)"), aw = term("send(a, w)");
  T fl = term("fl"), ry = term("reg(a) = y");
  REQUIRE(ast::gc::open());
  REQUIRE(semantics::state_gc::open());
  u.gc_open();
  auto b1 = u.act(b0, ax, Num(1));  // young beliefs, at times 1, 2 and 3
  auto b2 = u.act(b0, ay, Num(2));
  auto b3 = u.act(b0, az, Num(3));
  const uint64_t id1 = b1->id, id3 = b3->id;
  CHECK(u.bel(b2, ry) == Rational(1));  // an answer about b2 in bel's cache
  u.gc_mark(b1);
  u.gc_mark_from(Num(3));
  // By hand: b1 is marked, b3 is at time 3; b2 alone is freed (b0 is old: never).
  CHECK(u.gc_sweep() == 1);
  w.eng().prune_dead();
  semantics::state_gc::sweep();
  ast::gc::sweep();
  CHECK(u.act(b0, ax, Num(1))->id == id1);
  CHECK(u.act(b0, az, Num(3))->id == id3);
  // A belief made now takes b2's place: bel answers about it, not from b2's cache.
  auto b4 = u.act(b0, aw, Num(4));
  CHECK(u.bel(b4, ry) == Rational(0));
  CHECK(u.bel(b4, fl) == Rational(3, 10));
  // b2 is made again as a new belief (a new id), not answered by act's memo.
  auto again = u.act(b0, ay, Num(2));
  CHECK(again->id > b4->id);
  CHECK(u.bel(again, ry) == Rational(1));
  u.gc_close();
  semantics::state_gc::close();
  ast::gc::close();
}

TEST_CASE("run collection: off for programs that can enter solve", "[run_gc]") {
  World ship(shipreject_text(), "shipreject.pg");
  REQUIRE(ship.ok());
  CHECK_FALSE(online::mentions_solve(ship.d, ast::atom("savePaint")));
  World tiger(pgtest::read_file(pgtest::repo_file("programs/tiger_solve.pg")), "tiger_solve.pg");
  REQUIRE(tiger.ok());
  CHECK(online::mentions_solve(tiger.d, ast::atom("main")));
}
